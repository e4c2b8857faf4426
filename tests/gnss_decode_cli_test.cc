// `galio decode gnss`: the real NEO-M8N log to CSV (header, one row per dated epoch, to a file
// or stdout); a missing input or an unwritable output is a clear error, non-zero exit, and no
// file left behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli_runner.h"

namespace galio {
namespace {
namespace fs = std::filesystem;
using test_cli::Galio;
using test_cli::Result;

const std::string kLog = std::string(GALIO_SOURCE_DIR) + "/../shared/data/gnss/neo-m8n-nmea.log";
const std::string kHeader =
    "time_utc,latitude,longitude,altitude_msl,geoid_separation,fix,quality,satellites,hdop,vdop,"
    "speed_mps,course_deg";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class DecodeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("galio_decode_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(DecodeCli, RealLogToCsvFile) {
  const fs::path csv = dir_ / "fixes.csv";
  const Result r = Galio("decode gnss " + kLog + " --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.output;
  // The skip counts are reported: two broken '$' lines in the log's comment header.
  EXPECT_NE(r.output.find("1 malformed / 1 truncated"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("23 fixes"), std::string::npos) << r.output;
  std::ifstream in(csv);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::vector<std::string> lines = Lines(ss.str());
  // 23 dated epochs (the GLL before the first RMC has no date).
  ASSERT_EQ(lines.size(), 24u);
  EXPECT_EQ(lines[0], kHeader);
  EXPECT_EQ(lines[1],
            "2015-03-18T17:19:26.000Z,44.069010500,-121.314246333,1147.200,-21.300,"
            "3,1,14,0.91,1.27,0.060,");
  EXPECT_EQ(lines.back().substr(0, 24), "2015-03-18T17:19:48.000Z");
  for (const fs::directory_entry& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path(), csv) << "left behind: " << e.path();
  }
}

TEST_F(DecodeCli, WithoutOutWritesToStdout) {
  const Result r = Galio("decode gnss " + kLog);
  ASSERT_EQ(r.status, 0) << r.output;
  int rows = 0, headers = 0;
  for (const std::string& line : Lines(r.output)) {
    rows += line.rfind("2015-03-18T", 0) == 0;
    headers += line == kHeader;
  }
  EXPECT_EQ(headers, 1);
  EXPECT_EQ(rows, 23);
}

TEST_F(DecodeCli, MissingInputIsAnError) {
  const fs::path csv = dir_ / "fixes.csv";
  const std::string missing = (dir_ / "no-such.nmea").string();
  const Result r = Galio("decode gnss " + missing + " --out " + csv.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("No such file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(csv));
}

TEST_F(DecodeCli, NotAReceiverLogIsAnError) {
  const fs::path text = dir_ / "notes.txt";
  std::ofstream(text) << "these are not the sentences you are looking for\n";
  const Result r = Galio("decode gnss " + text.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no NMEA sentence or UBX frame"), std::string::npos) << r.output;
}

TEST_F(DecodeCli, UnwritableOutputLeavesNothing) {
  const fs::path csv = dir_ / "missing-folder" / "fixes.csv";
  const Result r = Galio("decode gnss " + kLog + " --out " + csv.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find(csv.string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(csv.parent_path()));
}

TEST_F(DecodeCli, DecodeNeedsAKind) {
  const Result r = Galio("decode");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("subcommand is required"), std::string::npos) << r.output;
  const Result help = Galio("decode --help");
  EXPECT_EQ(help.status, 0) << help.output;
  EXPECT_NE(help.output.find("gnss"), std::string::npos) << help.output;
}

}  // namespace
}  // namespace galio
