// A live LPMS-ME1 on a serial port (UART default 115200 baud 8N1): configures it in command
// mode, then hands out samples as they stream. A silent or vanished device never blocks:
// reads wait at most the port's timeout, commands at most their own; what arrived instead of
// a reply (nothing, or bytes without one frame, the mark of a wrong baud rate) is counted and
// named in the error.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "drivers/lpms/lpms_stream_decoder.h"
#include "drivers/serial/serial_port.h"

namespace galio {

// What Configure() sets.
struct LpmsStreamSettings {
  int stream_hz = 400;  // one of LpmsStreamRates()
  LpmsOutputFormat format;
};

class LpmsSerialSource {
 public:
  // Throws std::runtime_error naming the device when it cannot be opened or configured.
  LpmsSerialSource(const std::string& device, const SerialConfig& serial,
                   const LpmsDecoderConfig& decoder = {});

  // Waits at most the port's read timeout for bytes; returns the samples they complete (and
  // any that arrived during a command), often none. Throws std::runtime_error naming the
  // device when it fails or goes away.
  std::vector<ImuSample> Poll();

  // Writes one command frame and waits up to `timeout_s` for the device's answer: the register
  // for GET_CONFIG, an ACK for any other command. Samples arriving meanwhile are kept
  // for Poll(). Throws std::runtime_error on NACK, or on no answer in time with Diagnosis().
  LpmsReply Command(const std::vector<uint8_t>& frame, double timeout_s = 1.0);

  // Command mode, stream rate, output fields, float32 / int16, GET_CONFIG (checked against
  // the request), stream mode. Returns the device's register. Throws as Command(), and when
  // the device reports another configuration than the one set.
  LpmsConfigRegister Configure(const LpmsStreamSettings& settings, double timeout_s = 1.0);

  // One sentence on the link: silent, bytes without frames (wrong baud rate?), or the counts.
  std::string Diagnosis() const;

  LpmsDecodeCounters counters() const { return decoder_.counters(); }
  uint64_t bytes_read() const { return bytes_read_; }
  SerialPort& port() { return port_; }

 private:
  // One read into the decoder; replies go to `replies`.
  void ReadOnce(std::vector<LpmsReply>* replies);

  SerialPort port_;
  int baud_;
  LpmsStreamDecoder decoder_;
  std::vector<uint8_t> buffer_;
  std::vector<ImuSample> pending_;  // samples read while waiting for a reply
  uint64_t bytes_read_ = 0;
};

}  // namespace galio
