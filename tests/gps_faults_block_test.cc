// GPS and LiDAR faults of issue 16 on a `block` drive, end to end through `galio estimate` with
// GPS: a +100 m position jump held for 40 s (rejected throughout, a gps_wrong event), a 60 s GPS
// outage, a 3 s LiDAR gap and garbage between the NMEA sentences. Each run completes, reports
// the event, and stays within a bound of the clean run that follows from the fault.
//
// The block route is 346 m; at its own speed it lasts 74 s, too short for a 40 s jump after the
// alignment (at ~26 s) with fixes after it, so the jump and the outage have the drive at
// 12 km/h: 111 s, aligned at ~34 s, the faults from 40 s. The LiDAR gap and the garbage need
// less: the first 40 s at the route's speed. Each fixture's drive and clean run serve its
// tests; each faulted copy hard-links the clean files but the one it changes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/dataset/dataset_reader.h"
#include "drivers/files/tum_io.h"
#include "evaluation/trajectory_metrics.h"
#include "sensor_models/gnss/utc_time.h"
#include "tests/cli_runner.h"
#include "tests/suite_setup.h"

namespace galio {
namespace {
namespace fs = std::filesystem;
using test_cli::Galio;
using test_cli::Result;

std::vector<std::string> Lines(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces the hard link at `file` by a new file (the clean dataset's stays as it was).
void WriteNew(const fs::path& file, const std::string& bytes) {
  fs::remove(file);
  std::ofstream(file, std::ios::binary) << bytes;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";  // a line keeps its '\r'
  return text;
}

// `to` with every file of `from` hard-linked: a copy at no disk cost.
void LinkCopy(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const auto& e : fs::directory_iterator(from)) {
    if (e.is_directory()) {
      LinkCopy(e.path(), to / e.path().filename());
    } else {
      fs::create_hard_link(e.path(), to / e.path().filename());
    }
  }
}

std::string Checksum(const std::string& body) {
  unsigned c = 0;
  for (char ch : body) c ^= static_cast<unsigned char>(ch);
  char hex[3];
  std::snprintf(hex, sizeof(hex), "%02X", c);
  return hex;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> fields;
  std::stringstream ss(s);
  for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
  if (!s.empty() && s.back() == ',') fields.push_back("");
  return fields;
}

// An NMEA sentence's UTC time (seconds of the day) and the index of its latitude field, for the
// sentences that carry a position (GGA, RMC); false for the others.
bool PositionSentence(const std::vector<std::string>& f, double* sec_of_day, size_t* i_lat) {
  if (f.empty() || f[0].size() != 5) return false;  // talker and type: "GNGGA"
  const std::string kind = f[0].substr(2);
  if (kind != "GGA" && kind != "RMC") return false;
  *i_lat = kind == "GGA" ? 2 : 3;
  if (f.size() <= *i_lat + 1 || f[1].size() < 6 || f[*i_lat].empty()) return false;
  *sec_of_day = std::stoi(f[1].substr(0, 2)) * 3600 + std::stoi(f[1].substr(2, 2)) * 60 +
                std::stod(f[1].substr(4));
  return true;
}

// The sentence (without its CR) with its latitude moved north by `metres`, checksum redone.
std::string ShiftNorth(const std::string& sentence, double metres) {
  const size_t star = sentence.rfind('*');
  std::vector<std::string> f = Split(sentence.substr(1, star - 1));
  double sod = 0;
  size_t i = 0;
  if (!PositionSentence(f, &sod, &i)) return sentence;
  const double lat = std::stoi(f[i].substr(0, 2)) + std::stod(f[i].substr(2)) / 60.0;
  const double phi = lat * M_PI / 180, e2 = 6.69437999014e-3;
  const double meridian_radius =
      6378137.0 * (1 - e2) / std::pow(1 - e2 * std::sin(phi) * std::sin(phi), 1.5);
  const double moved = lat + metres / meridian_radius * 180 / M_PI;
  const int decimals = static_cast<int>(f[i].size() - f[i].find('.') - 1);
  const int deg = static_cast<int>(moved);
  char text[32];
  std::snprintf(text, sizeof(text), "%02d%0*.*f", deg, decimals + 3, decimals, (moved - deg) * 60);
  f[i] = text;
  std::string body = f[0];
  for (size_t k = 1; k < f.size(); ++k) body += "," + f[k];
  return "$" + body + "*" + Checksum(body);
}

struct EventRow {
  double t, duration;
  std::string kind, action, detail;
};

std::vector<EventRow> ReadEvents(const fs::path& file) {
  const std::vector<std::string> lines = Lines(file);
  EXPECT_FALSE(lines.empty());
  std::vector<EventRow> rows;
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = Split(lines[i]);
    EXPECT_GE(f.size(), 5u) << lines[i];
    if (f.size() < 5) continue;
    rows.push_back({std::stod(f[0]), std::stod(f[2]), f[1], f[3], lines[i]});
  }
  return rows;
}

struct GpsRow {
  double t, sigma_h;
  std::string verdict;
};

std::vector<GpsRow> ReadGps(const fs::path& file) {
  const std::vector<std::string> lines = Lines(file);
  std::vector<GpsRow> rows;
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = Split(lines[i]);
    if (f.size() >= 7) rows.push_back({std::stod(f[0]), std::stod(f[4]), f[6]});
  }
  return rows;
}

double Se3MeanError(const fs::path& truth, const fs::path& estimate) {
  EvaluationConfig ec;
  ec.alignment = AlignmentMode::kSe3;
  return EvaluateTrajectory(ReadTum(truth.string()), ReadTum(estimate.string()), ec)
      .position_error_m.mean;
}

// kSlow: the whole route at 12 km/h (111 s: long enough for the 40 s jump and the 60 s outage
// after the alignment), else its first 40 s at the route's own speed (aligned at ~26 s).
template <bool kSlow>
class BlockFaults : public ::testing::Test {
 protected:
  static constexpr double kFaultStart = 40.0;  // [s] after the alignment (~34 s at 12 km/h)

  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("galio_gps_faults_" + std::to_string(kSlow) +
                                                      "_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    setup_.Reset();
    const Result sim =
        Galio(std::string("simulate --scene block --seed 6 --no-render --threads 1 ") +
              (kSlow ? "--set vehicle.speed_kmh=12" : "--duration 40") + " --out " +
              (*root_ / "clean").string());
    if (!setup_.Require(sim.status == 0, "simulate: " + sim.output)) return;
    const Result est = Galio("estimate " + (*root_ / "clean").string() + " --no-map --out " +
                             (*root_ / "clean_run").string());
    setup_.Require(est.status == 0 && est.output.find("events: none") != std::string::npos,
                   "estimate of the clean drive: " + est.output);
  }
  void SetUp() override { setup_.Check(); }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }

  // The clean dataset hard-linked into `name`, with gnss.nmea's lines made by `edit` (given a
  // line without its CR and the sentence's dataset time, NaN for one without a time).
  template <typename Edit>
  fs::path WithNmea(const std::string& name, Edit edit) const {
    const fs::path data = *root_ / name;
    LinkCopy(*root_ / "clean", data);
    const DatasetReader clean((*root_ / "clean").string());
    const double start = std::fmod(ParseIso8601Utc(clean.info().start_time_utc), 86400.0);
    std::string out;
    for (std::string line : Lines(data / "gnss.nmea")) {
      const bool cr = !line.empty() && line.back() == '\r';
      if (cr) line.pop_back();
      double sod = 0, t = NAN;
      size_t i_lat = 0;
      const size_t star = line.rfind('*');
      if (!line.empty() && line[0] == '$' && star != std::string::npos &&
          PositionSentence(Split(line.substr(1, star - 1)), &sod, &i_lat)) {
        t = sod - start;
      }
      out += edit(line, t, cr ? "\r\n" : "\n");
    }
    WriteNew(data / "gnss.nmea", out);
    return data;
  }

  // `galio estimate` with GPS on `data` into a run folder beside it.
  static Result Estimate(const fs::path& data, fs::path* run) {
    *run = data.string() + "_run";
    return Galio("estimate " + data.string() + " --no-map --out " + run->string());
  }

  static fs::path Clean() { return *root_ / "clean"; }
  static fs::path CleanRun() { return *root_ / "clean_run"; }
  static double MedianSigmaH(const std::vector<GpsRow>& rows) {
    std::vector<double> s;
    for (const GpsRow& r : rows) s.push_back(r.sigma_h);
    std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
    return s[s.size() / 2];
  }

  static fs::path* root_;
  static inline test::SuiteSetup setup_;
};
template <bool kSlow>
fs::path* BlockFaults<kSlow>::root_ = nullptr;
using GpsFaultsBlock = BlockFaults<true>;        // the jump and the outage
using GpsFaultsShortBlock = BlockFaults<false>;  // the LiDAR gap and the NMEA garbage

TEST_F(GpsFaultsBlock, AFortySecondHundredMetreJumpIsRejectedThroughout) {
  const double t0 = kFaultStart, t1 = kFaultStart + 40;
  const fs::path data = WithNmea("jump", [&](const std::string& line, double t, const char* end) {
    return (t >= t0 - 1e-6 && t < t1 - 1e-6 ? ShiftNorth(line, 100.0) : line) + end;
  });
  fs::path run;
  const Result r = Estimate(data, &run);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("GPS judged wrong from t = 40.0 s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("events: 1 gps_wrong"), std::string::npos) << r.output;

  // Every jumped fix rejected, and every fix of the clean run outside the jump judged the same.
  const std::vector<GpsRow> fixes = ReadGps(run / "gps.csv"),
                            clean = ReadGps(CleanRun() / "gps.csv");
  ASSERT_EQ(fixes.size(), clean.size());
  int jumped = 0;
  for (size_t i = 0; i < fixes.size(); ++i) {
    if (fixes[i].t >= t0 - 1e-6 && fixes[i].t < t1 - 1e-6) {
      ++jumped;
      EXPECT_EQ(fixes[i].verdict, "rejected") << "fix at t = " << fixes[i].t;
    } else if (fixes[i].t >= t1 + 5) {  // the graph settled back on the fixes
      EXPECT_EQ(fixes[i].verdict, clean[i].verdict) << "fix at t = " << fixes[i].t;
    }
  }
  EXPECT_EQ(jumped, 40);
  const std::vector<EventRow> events = ReadEvents(run / "events.csv");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "gps_wrong");
  EXPECT_EQ(events[0].action, "rejected");
  EXPECT_NEAR(events[0].t, t0, 1e-3);              // from the first rejected fix
  EXPECT_NEAR(events[0].duration, t1 - t0, 1e-3);  // to the first that agrees again
  // The loop closures are kept: the GPS moving is no reason to drop them.
  EXPECT_EQ(Lines(run / "loops.csv").size(), Lines(CleanRun() / "loops.csv").size());

  // The bound. Rejected throughout, the run fuses the clean run's fixes but the 40 jumped ones,
  // with the same odometry: it lacks those fixes' information, at best (independent errors)
  // sigma_h / sqrt(40) of position over the stretch, so its SE(3)-aligned error can grow by
  // that much at most (0.3 m with the fixes' sigma_h of about 2 m). A single 100 m fix
  // accepted at sigma_h pulls the graph by metres.
  const double sigma_h = MedianSigmaH(clean);
  const double e_clean = Se3MeanError(Clean() / "ground_truth.tum", CleanRun() / "trajectory.tum");
  const double e_jump = Se3MeanError(Clean() / "ground_truth.tum", run / "trajectory.tum");
  std::printf("SE(3) mean error: clean %.3f m, 40 s jump %.3f m (bound +%.3f m)\n", e_clean, e_jump,
              sigma_h / std::sqrt(jumped));
  EXPECT_LT(e_jump, e_clean + sigma_h / std::sqrt(jumped));
}

TEST_F(GpsFaultsBlock, ASixtySecondOutageIsCarriedByTheOdometry) {
  const double t0 = kFaultStart, t1 = kFaultStart + 60;
  double epoch_t = NAN;  // the time of the epoch a line belongs to (its first sentence's)
  const fs::path data = WithNmea("outage", [&](const std::string& line, double t, const char* end) {
    if (!std::isnan(t)) epoch_t = t;
    return epoch_t >= t0 - 1e-6 && epoch_t < t1 - 1e-6 ? std::string() : line + end;
  });
  fs::path run;
  const Result r = Estimate(data, &run);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("events: 1 gps_outage"), std::string::npos) << r.output;
  const std::vector<EventRow> events = ReadEvents(run / "events.csv");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "gps_outage");
  EXPECT_EQ(events[0].action, "odometry_only");
  EXPECT_NEAR(events[0].t, t0 - 1, 1e-3);  // from the last fix before it (1 Hz)
  EXPECT_NEAR(events[0].duration, t1 - t0 + 1, 1e-3);

  // The bound. Through the outage the graph follows the LiDAR-inertial odometry, whose own
  // SE(3)-aligned error over the whole clean drive (trajectory_odometry.tum) bounds how far
  // that stretch's shape can be from the truth; the 60 missing fixes add at most their
  // information, sigma_h / sqrt(60), as for the jump.
  const std::vector<GpsRow> clean = ReadGps(CleanRun() / "gps.csv");
  EXPECT_EQ(ReadGps(run / "gps.csv").size() + 60, clean.size());
  const fs::path truth = Clean() / "ground_truth.tum";
  const double e_clean = Se3MeanError(truth, CleanRun() / "trajectory.tum");
  const double e_odometry = Se3MeanError(truth, CleanRun() / "trajectory_odometry.tum");
  const double e_outage = Se3MeanError(truth, run / "trajectory.tum");
  const double bound = e_clean + e_odometry + MedianSigmaH(clean) / std::sqrt(60.0);
  std::printf(
      "SE(3) mean error: clean %.3f m (odometry %.3f m), 60 s outage %.3f m (bound %.3f m)\n",
      e_clean, e_odometry, e_outage, bound);
  EXPECT_LT(e_outage, bound);
}

TEST_F(GpsFaultsShortBlock, NmeaGarbageBetweenSentencesCostsNoFixAndIsReported) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> length(1, 40), byte(0, 255);
  int line_no = 0;
  size_t inserted = 0;
  const fs::path data = WithNmea("garbage", [&](const std::string& line, double, const char* end) {
    std::string out = line + end;
    if (++line_no % 10 != 0) return out;
    for (int n = length(rng); n > 0; --n) {
      const char c = static_cast<char>(byte(rng));
      if (c == '$') continue;  // between sentences, not the start of one
      out += c;
      ++inserted;
    }
    return out;
  });
  fs::path run;
  const Result r = Estimate(data, &run);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("events: 1 gnss_garbage"), std::string::npos) << r.output;
  const std::vector<EventRow> events = ReadEvents(run / "events.csv");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "gnss_garbage");
  EXPECT_EQ(events[0].action, "skipped");
  // Every inserted byte is outside a sentence (a CR or LF among them too).
  EXPECT_NE(events[0].detail.find("skipped " + std::to_string(inserted) + " bytes outside any"),
            std::string::npos)
      << events[0].detail << " (" << inserted << " inserted)";
  // The bound: garbage between sentences loses no fix, so the same fixes make the same run.
  EXPECT_EQ(ReadText(run / "gps.csv"), ReadText(CleanRun() / "gps.csv"));
  EXPECT_EQ(ReadText(run / "trajectory.tum"), ReadText(CleanRun() / "trajectory.tum"));
}

TEST_F(GpsFaultsShortBlock, AThreeSecondLidarGapIsDeadReckonedByTheImu) {
  const double t0 = 30.0, t1 = 33.0;
  const fs::path data = *root_ / "lidar_gap";
  LinkCopy(Clean(), data);
  std::vector<std::string> index;
  size_t cut = 0;
  for (const std::string& l : Lines(data / "lidar" / "index.csv")) {
    const size_t comma = l.find(',');
    const bool header = index.empty();
    const double t_start = header ? -1 : std::stod(l.substr(comma + 1));
    if (t_start >= t0 - 1e-6 && t_start < t1 - 1e-6) {
      ++cut;
    } else {
      index.push_back(l);
    }
  }
  EXPECT_EQ(cut, 30u);
  WriteNew(data / "lidar" / "index.csv", Join(index));
  fs::path run;
  const Result r = Estimate(data, &run);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("events: 1 lidar_gap"), std::string::npos) << r.output;
  const std::vector<EventRow> events = ReadEvents(run / "events.csv");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "lidar_gap");
  EXPECT_EQ(events[0].action, "imu_dead_reckoning");
  EXPECT_NEAR(events[0].t, t0, 0.01);  // the end of the revolution before
  EXPECT_NEAR(events[0].duration, t1 - t0, 0.01);

  // The bound. Across the gap the IMU alone predicts: with the accelerometer bias known to
  // about 0.05 m/s^2, its position error after T = 3 s is up to 0.5 b T^2 = 0.23 m, and the
  // first revolution after it registers against the map again, so no pose of the drive is
  // further off than that: the SE(3)-aligned mean cannot grow by more.
  const fs::path truth = Clean() / "ground_truth.tum";
  const double e_clean = Se3MeanError(truth, CleanRun() / "trajectory.tum");
  const double e_gap = Se3MeanError(truth, run / "trajectory.tum");
  const double bound = 0.5 * 0.05 * (t1 - t0) * (t1 - t0);
  std::printf("SE(3) mean error: clean %.3f m, 3 s LiDAR gap %.3f m (bound +%.3f m)\n", e_clean,
              e_gap, bound);
  EXPECT_LT(e_gap, e_clean + bound);
  EXPECT_EQ(ReadTum((run / "trajectory.tum").string()).size() + cut,
            ReadTum((CleanRun() / "trajectory.tum").string()).size());
}

}  // namespace
}  // namespace galio
