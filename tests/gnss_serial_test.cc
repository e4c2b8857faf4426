// The serial source: a pseudo terminal stands in for the receiver's port; the real NEO-M8N log
// written into it in pieces comes out as the fixes the log reader gives. Missing devices,
// files that are not terminals and non-standard baud rates are clear errors; a silent port
// returns after its timeout; a port that goes away is an error, not a hang.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "drivers/gnss/gnss_log_reader.h"
#include "drivers/gnss/gnss_serial_source.h"

namespace galio {
namespace {

const std::string kLog = std::string(GALIO_SOURCE_DIR) + "/../shared/data/gnss/neo-m8n-nmea.log";

std::string ErrorOf(const std::string& device, const SerialConfig& config) {
  try {
    SerialPort port(device, config);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(GnssSerial, BadDevicesAndRatesAreClearErrors) {
  const std::string missing = "/dev/galio-no-such-receiver";
  std::string e = ErrorOf(missing, {});
  EXPECT_NE(e.find(missing), std::string::npos) << e;
  EXPECT_NE(e.find("No such file"), std::string::npos) << e;

  e = ErrorOf(kLog, {});  // a regular file
  EXPECT_NE(e.find("not a serial device"), std::string::npos) << e;

  SerialConfig odd;
  odd.baud = 12345;
  e = ErrorOf("/dev/null", odd);
  EXPECT_NE(e.find("12345"), std::string::npos) << e;
  EXPECT_EQ(StandardBaudRates().front(), 1200);
  EXPECT_EQ(StandardBaudRates().back(), 921600);
}

class PseudoTerminal {
 public:
  PseudoTerminal() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
      throw std::runtime_error("no pseudo terminal");
    }
    slave_ = ::ptsname(master_);
  }
  ~PseudoTerminal() { Close(); }
  void Write(const std::string& bytes) {
    ASSERT_EQ(::write(master_, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }
  void Close() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
  }
  const std::string& slave() const { return slave_; }

 private:
  int master_ = -1;
  std::string slave_;
};

TEST(GnssSerial, LogThroughAPseudoTerminalGivesTheLogReadersFixes) {
  std::ifstream in(kLog, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string log = ss.str();
  const GnssLog expected = DecodeGnssLog(kLog);

  PseudoTerminal pty;
  SerialConfig config;
  config.baud = 115200;
  config.read_timeout_s = 0.05;
  GnssSerialSource source(pty.slave(), config, 0.0);
  EXPECT_TRUE(source.Poll().empty());  // nothing sent yet: back after the timeout

  std::vector<GnssFix> fixes;
  // Pieces smaller than the terminal's buffer, each read before the next is written (a poll
  // returns as soon as bytes are there; the bound only keeps a broken port from hanging).
  for (size_t at = 0; at < log.size(); at += 333) {
    pty.Write(log.substr(at, 333));
    const size_t written = std::min(log.size(), at + 333);
    for (int i = 0; i < 100 && source.bytes_read() < written; ++i) {
      for (const GnssFix& f : source.Poll()) fixes.push_back(f);
    }
  }
  EXPECT_EQ(source.bytes_read(), log.size());
  // The last epoch stays open: NMEA epochs end when the next begins.
  ASSERT_EQ(fixes.size(), expected.fixes.size() - 1);
  for (size_t i = 0; i < fixes.size(); ++i) {
    EXPECT_EQ(fixes[i].utc, expected.fixes[i].utc);
    EXPECT_EQ(fixes[i].latitude, expected.fixes[i].latitude);
    EXPECT_EQ(fixes[i].altitude_msl, expected.fixes[i].altitude_msl);
  }
  EXPECT_EQ(source.counters().framer.nmea_sentences, expected.counters.framer.nmea_sentences);

  // The receiver goes away: an error naming the port.
  pty.Close();
  try {
    for (int i = 0; i < 3; ++i) source.Poll();
    ADD_FAILURE() << "no error after the device closed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(pty.slave()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace galio
