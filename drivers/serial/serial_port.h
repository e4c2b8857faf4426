// A serial device (UART, USB CDC-ACM such as a u-blox receiver's /dev/ttyACM0, a pseudo
// terminal in tests) in raw mode, 8N1, no flow control, read with a timeout so that a silent
// device never blocks its reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace galio {

struct SerialConfig {
  int baud = 9600;              // one of StandardBaudRates(); u-blox NMEA default 9600
  double read_timeout_s = 1.0;  // longest wait of one Read() for the first byte [s]
};

// The rates termios can set: 1200 .. 921600 baud.
const std::vector<int>& StandardBaudRates();

class SerialPort {
 public:
  // Opens and configures `device`. Throws std::runtime_error naming the device and the reason
  // when it is missing, cannot be opened, is not a terminal, or the baud rate is not standard.
  SerialPort(const std::string& device, const SerialConfig& config = {});
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Up to `size` bytes into `data`; 0 when nothing arrived within the timeout. Throws
  // std::runtime_error when the device fails or goes away (a USB receiver unplugged).
  size_t Read(uint8_t* data, size_t size);
  // All of `data` (e.g. UBX configuration frames); throws on failure.
  void Write(const uint8_t* data, size_t size);

  const std::string& device() const { return device_; }

 private:
  std::string device_;
  SerialConfig config_;
  int fd_ = -1;
};

}  // namespace galio
