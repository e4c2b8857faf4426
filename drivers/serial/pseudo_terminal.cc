#include "drivers/serial/pseudo_terminal.h"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace galio {

PseudoTerminal::PseudoTerminal() {
  const auto fail = [this](const std::string& what) {
    const std::string why = std::strerror(errno);
    if (master_ >= 0) ::close(master_);
    return std::runtime_error("cannot create a pseudo terminal: " + what + ": " + why);
  };
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (master_ < 0) throw fail("posix_openpt");
  if (::grantpt(master_) != 0 || ::unlockpt(master_) != 0) throw fail("grantpt/unlockpt");
  char name[128];
  if (::ptsname_r(master_, name, sizeof(name)) != 0) throw fail("ptsname");
  device_ = name;
  // Raw mode on the slave, kept by the terminal after this descriptor closes. Closing it also
  // marks the terminal as hung up until a reader opens it (ReaderPresent).
  const int slave = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave < 0) throw fail("open " + device_);
  struct termios tio;
  const bool ok = ::tcgetattr(slave, &tio) == 0 && (::cfmakeraw(&tio), true) &&
                  ::tcsetattr(slave, TCSANOW, &tio) == 0;
  ::close(slave);
  if (!ok) throw fail("raw mode on " + device_);
}

PseudoTerminal::~PseudoTerminal() {
  if (master_ >= 0) ::close(master_);
}

size_t PseudoTerminal::Write(const uint8_t* data, size_t size) {
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(master_, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EAGAIN: the terminal's buffer is full; EIO: hung up
    done += static_cast<size_t>(n);
  }
  written_ += done;
  dropped_ += size - done;
  return done;
}

bool PseudoTerminal::ReaderPresent() const {
  struct pollfd p = {master_, POLLOUT, 0};
  if (::poll(&p, 1, 0) < 0) return false;
  return (p.revents & POLLHUP) == 0;
}

}  // namespace galio
