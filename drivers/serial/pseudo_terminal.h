// The device side of an emulated serial port: a pseudo terminal whose slave (/dev/pts/N) a
// reader opens as it would a USB receiver's /dev/ttyACM0, for `galio stream` and tests.
//
// The slave is set to raw mode once here, so bytes written before the reader configures it
// are not echoed or translated. Writes never block: like a UART with nobody listening, bytes
// the terminal cannot take (no reader, or one too slow) are dropped and counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace galio {

class PseudoTerminal {
 public:
  // Throws std::runtime_error when no pseudo terminal can be created.
  PseudoTerminal();
  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  // The slave's path, e.g. /dev/pts/3.
  const std::string& device() const { return device_; }

  // Writes what the terminal takes now; returns the bytes written (the rest are dropped).
  size_t Write(const uint8_t* data, size_t size);
  // A reader has the slave open (it was opened since this terminal was created and is still).
  bool ReaderPresent() const;

  uint64_t bytes_written() const { return written_; }
  uint64_t bytes_dropped() const { return dropped_; }

 private:
  int master_ = -1;
  std::string device_;
  uint64_t written_ = 0, dropped_ = 0;
};

}  // namespace galio
