#include "drivers/lpms/lpms_serial_source.h"

#include <chrono>
#include <stdexcept>

#include "drivers/lpms/lpbus_bytes.h"
#include "drivers/lpms/lpms_commands.h"

namespace galio {

LpmsSerialSource::LpmsSerialSource(const std::string& device, const SerialConfig& serial,
                                   const LpmsDecoderConfig& decoder)
    : port_(device, serial), baud_(serial.baud), decoder_(decoder), buffer_(4096) {}

void LpmsSerialSource::ReadOnce(std::vector<LpmsReply>* replies) {
  const size_t n = port_.Read(buffer_.data(), buffer_.size());
  bytes_read_ += n;
  if (n > 0) decoder_.Feed(buffer_.data(), n, &pending_, replies);
}

std::vector<ImuSample> LpmsSerialSource::Poll() {
  ReadOnce(nullptr);
  std::vector<ImuSample> out;
  out.swap(pending_);
  return out;
}

LpmsReply LpmsSerialSource::Command(const std::vector<uint8_t>& frame, double timeout_s) {
  const uint16_t command = frame.size() >= kLpbusHeaderSize ? lpbus_bytes::U16(&frame[3]) : 0;
  const std::string name = LpbusCommandName(command);
  port_.Write(frame.data(), frame.size());
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  std::vector<LpmsReply> replies;
  do {
    replies.clear();
    ReadOnce(&replies);
    for (const LpmsReply& r : replies) {
      if (r.kind == LpmsReply::Kind::kNack) {
        throw std::runtime_error("LPMS on '" + port_.device() + "' refused " + name + " (NACK)");
      }
      // GET_CONFIG is answered by the register, every other command by an ACK.
      const bool answers = command == kLpbusGetConfig ? r.kind == LpmsReply::Kind::kConfig
                                                      : r.kind == LpmsReply::Kind::kAck;
      if (answers) return r;
    }
  } while (Clock::now() < deadline);
  throw std::runtime_error("LPMS on '" + port_.device() + "': no answer to " + name + " within " +
                           std::to_string(timeout_s) + " s; " + Diagnosis());
}

LpmsConfigRegister LpmsSerialSource::Configure(const LpmsStreamSettings& settings,
                                               double timeout_s) {
  // Build every frame first: a bad setting is an error before the device is touched.
  const std::vector<uint8_t> rate = LpmsSetStreamFrequency(settings.stream_hz);
  const std::vector<uint8_t> fields = LpmsSetTransmitData(settings.format.fields);
  Command(LpmsGotoCommandMode(), timeout_s);
  Command(rate, timeout_s);
  Command(fields, timeout_s);
  Command(LpmsSetDataMode(settings.format.int16), timeout_s);
  const LpmsReply config = Command(LpmsGetConfig(), timeout_s);
  if (!(config.config.format == settings.format) || config.config.stream_hz != settings.stream_hz) {
    throw std::runtime_error(
        "LPMS on '" + port_.device() + "' reports " + config.config.format.Describe() + " at " +
        std::to_string(config.config.stream_hz) + " Hz after being set to " +
        settings.format.Describe() + " at " + std::to_string(settings.stream_hz) + " Hz");
  }
  Command(LpmsGotoStreamMode(), timeout_s);
  return config.config;
}

std::string LpmsSerialSource::Diagnosis() const {
  const LpmsDecodeCounters c = decoder_.counters();
  if (bytes_read_ == 0) {
    return "no bytes from '" + port_.device() + "' (device silent, unpowered or not connected)";
  }
  if (c.framer.frames == 0) {
    return std::to_string(bytes_read_) + " bytes from '" + port_.device() +
           "' without one LP-BUS frame: wrong baud rate (" + std::to_string(baud_) +
           " set; the LPMS-ME1 default is 115200)?";
  }
  return std::to_string(bytes_read_) + " bytes from '" + port_.device() + "'; " + c.Summary();
}

}  // namespace galio
