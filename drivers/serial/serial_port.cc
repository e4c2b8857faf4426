#include "drivers/serial/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace galio {
namespace {

struct BaudRate {
  int baud;
  speed_t code;
};

const BaudRate kRates[] = {{1200, B1200},     {2400, B2400},     {4800, B4800},
                           {9600, B9600},     {19200, B19200},   {38400, B38400},
                           {57600, B57600},   {115200, B115200}, {230400, B230400},
                           {460800, B460800}, {921600, B921600}};

}  // namespace

const std::vector<int>& StandardBaudRates() {
  static const std::vector<int> rates = [] {
    std::vector<int> r;
    for (const BaudRate& b : kRates) r.push_back(b.baud);
    return r;
  }();
  return rates;
}

SerialPort::SerialPort(const std::string& device, const SerialConfig& config)
    : device_(device), config_(config) {
  const auto fail = [&](const std::string& why) {
    return std::runtime_error("serial port '" + device + "': " + why);
  };
  const BaudRate* rate = nullptr;
  for (const BaudRate& b : kRates) {
    if (b.baud == config.baud) rate = &b;
  }
  if (!rate) throw fail("baud rate " + std::to_string(config.baud) + " is not a standard rate");
  if (!(config.read_timeout_s > 0 && config.read_timeout_s <= 3600)) {
    throw fail("read timeout must be in (0, 3600] s");
  }
  // O_NONBLOCK: do not wait for a modem's carrier to open; reads wait in poll() instead.
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw fail(std::string("cannot open: ") + std::strerror(errno));
  struct termios tio;
  if (::tcgetattr(fd_, &tio) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw fail("not a serial device (" + why + ")");
  }
  ::cfmakeraw(&tio);  // no echo, no line editing, no CR/LF translation, 8 bits
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  tio.c_iflag &= ~(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, rate->code) != 0 || ::cfsetospeed(&tio, rate->code) != 0 ||
      ::tcsetattr(fd_, TCSANOW, &tio) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw fail("cannot configure " + std::to_string(config.baud) + " baud raw 8N1: " + why);
  }
  ::tcflush(fd_, TCIFLUSH);  // bytes from before we listened are of no epoch we can complete
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

size_t SerialPort::Read(uint8_t* data, size_t size) {
  struct pollfd p = {fd_, POLLIN, 0};
  const int timeout_ms = static_cast<int>(std::ceil(config_.read_timeout_s * 1000.0));
  int ready;
  do {
    ready = ::poll(&p, 1, timeout_ms);
  } while (ready < 0 && errno == EINTR);
  if (ready < 0) throw std::runtime_error("serial port '" + device_ + "': " + std::strerror(errno));
  if (ready == 0) return 0;
  if (p.revents & (POLLERR | POLLNVAL)) {
    throw std::runtime_error("serial port '" + device_ + "': device error");
  }
  const ssize_t n = ::read(fd_, data, size);
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return 0;
    throw std::runtime_error("serial port '" + device_ + "': " + std::strerror(errno));
  }
  if (n == 0 && (p.revents & POLLHUP)) {
    throw std::runtime_error("serial port '" + device_ + "': device closed (hang-up)");
  }
  return static_cast<size_t>(n);
}

void SerialPort::Write(const uint8_t* data, size_t size) {
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) {
      // The output buffer is full: wait for room, but no longer than a read would.
      struct pollfd p = {fd_, POLLOUT, 0};
      if (::poll(&p, 1, static_cast<int>(std::ceil(config_.read_timeout_s * 1000.0))) <= 0) {
        throw std::runtime_error("serial port '" + device_ + "': write timed out");
      }
      continue;
    }
    if (n < 0) {
      throw std::runtime_error("serial port '" + device_ + "': " + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
}

}  // namespace galio
