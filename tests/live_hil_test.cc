// Hardware in the loop: `galio stream` sends a simulated block drive as the devices' own byte
// streams (VLP-16 UDP packets on loopback, GNSS and IMU bytes on pseudo terminals) at the
// drive's pace, `galio live` runs the estimator on them, and its trajectory must be the one
// `galio estimate` computes from the recorded dataset. Also: the recorded streams (pcap and
// logs) through the same live path, a missing device is an error naming it, and SIGINT ends a
// run with every output written.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "drivers/files/tum_io.h"
#include "sensor_models/gnss/utc_time.h"
#include "tests/cli_runner.h"

extern char** environ;

namespace galio {
namespace {
namespace fs = std::filesystem;
using test_cli::Galio;
using test_cli::Result;

// GALIO_TEST_TIME_SCALE (ci/sanitize.sh sets it) stretches the waits on galio's own work: the
// sanitizer build runs it 4-22 times slower, and a wait sized for Release would time the
// sanitizer, not galio. 1 when unset.
double TimeScale() {
  const char* v = std::getenv("GALIO_TEST_TIME_SCALE");
  const double scale = v ? std::atof(v) : 1.0;
  return scale >= 1 ? scale : 1.0;
}

// A galio process in the background, its stdout on a pipe (stderr to a file).
class Background {
 public:
  Background(const std::vector<std::string>& args, const fs::path& stderr_file) {
    int out[2];
    if (pipe(out) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> all = {GALIO_BINARY};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, GALIO_BINARY, &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    out_ = out[0];
  }
  ~Background() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
  }
  bool running() const { return pid_ > 0; }

  // The next stdout line, waiting at most `timeout_s`; empty on timeout or end.
  std::string ReadLine(double timeout_s) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (true) {
      const size_t nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        const std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return "";
      pollfd p = {out_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count() * 1000) + 1) <= 0) continue;
      char chunk[4096];
      const ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) return "";
      buffer_.append(chunk, static_cast<size_t>(n));
    }
  }
  void Signal(int sig) const {
    if (pid_ > 0) kill(pid_, sig);
  }
  // Exit status after waiting at most `timeout_s`; -1 when it did not end (it is then killed).
  int Wait(double timeout_s) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  std::string buffer_;
};

// Two UDP ports nobody uses now on the loopback interface (both bound while choosing, so they
// differ).
std::pair<int, int> FreeUdpPorts() {
  int fd[2], port[2];
  for (int i = 0; i < 2; ++i) {
    fd[i] = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd[i], reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    getsockname(fd[i], reinterpret_cast<sockaddr*>(&a), &n);
    port[i] = ntohs(a.sin_port);
  }
  close(fd[0]);
  close(fd[1]);
  return {port[0], port[1]};
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The stream's devices, from its first stdout lines ("gnss /dev/pts/N", "imu /dev/pts/M").
struct Devices {
  std::string gnss, imu;
};
Devices ReadDevices(Background* stream) {
  Devices d;
  for (int i = 0; i < 3 && (d.gnss.empty() || d.imu.empty()); ++i) {
    const std::string line = stream->ReadLine(10.0);
    if (line.rfind("gnss ", 0) == 0) d.gnss = line.substr(5);
    if (line.rfind("imu ", 0) == 0) d.imu = line.substr(4);
  }
  return d;
}

// Pose differences of `streamed` against `recorded` at the same times: every streamed pose
// must have a recorded one.
struct PoseDifference {
  size_t poses = 0;
  double max_m = 0, mean_m = 0, max_deg = 0;
};
PoseDifference Compare(const Trajectory& recorded, const Trajectory& streamed) {
  std::map<long, Eigen::Isometry3d> by_ms;
  for (const StampedPose& p : recorded) by_ms[std::lround(p.t * 1e3)] = p.T_world_body;
  PoseDifference d;
  for (const StampedPose& p : streamed) {
    const auto it = by_ms.find(std::lround(p.t * 1e3));
    EXPECT_NE(it, by_ms.end()) << "a pose at t = " << p.t << " the dataset's run has not";
    if (it == by_ms.end()) continue;
    const double m = (it->second.translation() - p.T_world_body.translation()).norm();
    const double a =
        Eigen::AngleAxisd(it->second.linear().transpose() * p.T_world_body.linear()).angle() * 180 /
        M_PI;
    d.max_m = std::max(d.max_m, m);
    d.max_deg = std::max(d.max_deg, a);
    d.mean_m += m;
    ++d.poses;
  }
  if (d.poses > 0) d.mean_m /= d.poses;
  return d;
}

class LiveHil : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("galio_live_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A 12 s block drive with the devices' byte streams (lidar.pcap, imu.lpbus).
  fs::path Simulate() {
    const fs::path ds = dir_ / "ds";
    const Result r = Galio(
        "simulate --scene block --duration 12 --no-render --threads 1 --pcap "
        "--device-streams --out " +
        ds.string());
    EXPECT_EQ(r.status, 0) << r.output;
    return ds;
  }
  // `galio stream` on the dataset, waiting for its readers; the pseudo terminals it made.
  std::unique_ptr<Background> Stream(const fs::path& ds, int data_port, int position_port,
                                     Devices* devices) {
    auto s = std::make_unique<Background>(
        std::vector<std::string>{"stream", ds.string(), "--lidar",
                                 "udp://127.0.0.1:" + std::to_string(data_port), "--position-port",
                                 std::to_string(position_port), "--wait"},
        dir_ / "stream.err");
    *devices = ReadDevices(s.get());
    return s;
  }
  std::string LiveArgs(const Devices& d, int data_port, int position_port, const fs::path& out) {
    // No revolution is dropped when a loaded machine runs the estimator slower than the drive:
    // the backlog is then processed at the end. The comparison is about the data, not speed.
    return "live --lidar udp://127.0.0.1:" + std::to_string(data_port) +
           " --set live.devices.lidar_position_port=" + std::to_string(position_port) +
           " --set live.max_backlog=10000 --gnss " + d.gnss + " --imu " + d.imu + " --out " +
           out.string();
  }
  fs::path dir_;
};

TEST_F(LiveHil, StreamedDriveGivesTheRecordedDatasetsTrajectory) {
  const fs::path ds = Simulate();
  // About as long as the live run (which ends within a revolution of 9 s): a later re-levelling of
  // the frame (the window's gravity, once the drive has turned) would move the earlier poses too.
  const Result est = Galio("estimate " + ds.string() + " --no-gps --duration 9.5 --out " +
                           (dir_ / "est").string());
  ASSERT_EQ(est.status, 0) << est.output;
  const Result est_gps = Galio("estimate " + ds.string() + " --out " + (dir_ / "est_gps").string());
  ASSERT_EQ(est_gps.status, 0) << est_gps.output;

  const auto [data_port, position_port] = FreeUdpPorts();
  Devices devices;
  std::unique_ptr<Background> stream = Stream(ds, data_port, position_port, &devices);
  ASSERT_FALSE(devices.gnss.empty() || devices.imu.empty()) << ReadText(dir_ / "stream.err");
  const fs::path live = dir_ / "live";
  const Result r = Galio(LiveArgs(devices, data_port, position_port, live) + " --duration 9");
  ASSERT_EQ(r.status, 0) << r.output << ReadText(dir_ / "stream.err");
  EXPECT_NE(r.output.find("live "), std::string::npos) << "no status line\n" << r.output;

  // The run's clock: UTC from the PPS-locked position packets, origin the drive's start.
  const YAML::Node meta = YAML::LoadFile((live / "live.yaml").string());
  EXPECT_EQ(meta["time_origin_utc"].as<std::string>(), "2026-06-01T02:00:00.000Z") << r.output;
  EXPECT_EQ(meta["ended"].as<std::string>(), "duration");
  EXPECT_EQ(meta["revolutions"]["dropped"].as<int>(), 0);
  EXPECT_NE(meta["inputs"]["lidar"]["health"].as<std::string>().find("PPS-locked"),
            std::string::npos);

  // Same revolutions, same poses. Both trajectories are in the odometry frame of their first
  // state (the GPS cannot align in 9 s), which both runs put at the same revolution.
  const Trajectory streamed = ReadTum((live / "trajectory.tum").string());
  // 9 s at 10 Hz, less the estimator's initialisation (the first 0.9 s).
  ASSERT_GE(streamed.size(), 80u);
  const PoseDifference d = Compare(ReadTum((dir_ / "est" / "trajectory.tum").string()), streamed);
  EXPECT_EQ(d.poses, streamed.size());
  std::printf(
      "live vs estimate over %zu poses: position max %.2f mm mean %.2f mm, rotation max "
      "%.4f deg\n",
      d.poses, 1e3 * d.max_m, 1e3 * d.mean_m, d.max_deg);
  // What may differ: (1) the VLP-16 wire format rounds ranges to 2 mm and azimuths to 0.01 deg;
  // replaying the same packets from the recorded files with exact clocks
  // (RecordedStreamsThroughTheLivePath) gives 2.1 mm max, 1.0 mm mean, 0.007 deg. (2) Timing:
  // the IMU's clock is bridged by receive times, wrong by the difference of the least transport
  // delays of the two links, well under 1 ms on loopback; a 1 ms IMU clock error costs about
  // 0.1 mm and 0.012 deg here, 5 ms 7 mm and 0.08 deg. The bounds leave room for (1) and a 1 ms
  // error, and catch 3 ms or more.
  EXPECT_LT(d.max_m, 0.005);
  EXPECT_LT(d.mean_m, 0.002);
  EXPECT_LT(d.max_deg, 0.04);

  // The fixes came through the receiver's pseudo terminal: the same ones as from gnss.nmea
  // (live's ENU origin is the first fix, the dataset's its declared origin, so compare
  // positions relative to the first fix).
  const auto rows = [](const fs::path& csv) {
    std::vector<std::vector<double>> out;
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::stringstream s(line);
      std::vector<double> v;
      std::string cell;
      for (int i = 0; i < 4 && std::getline(s, cell, ','); ++i) v.push_back(std::stod(cell));
      out.push_back(v);
    }
    return out;
  };
  const auto fixes_live = rows(live / "gps.csv"), fixes_est = rows(dir_ / "est_gps" / "gps.csv");
  ASSERT_GE(fixes_live.size(), 8u);
  ASSERT_LE(fixes_live.size(), fixes_est.size());
  for (size_t i = 0; i < fixes_live.size(); ++i) {
    EXPECT_NEAR(fixes_live[i][0], fixes_est[i][0], 1e-6) << i;
    for (int a = 1; a <= 3; ++a) {
      // gps.csv keeps millimetres; the two ENU frames differ by metres, so by nothing here.
      EXPECT_NEAR(fixes_live[i][a] - fixes_live[0][a], fixes_est[i][a] - fixes_est[0][a], 0.0025)
          << i << " " << a;
    }
  }
  stream->Signal(SIGTERM);
  EXPECT_EQ(stream->Wait(5.0), 0);
}

TEST_F(LiveHil, SigintEndsTheRunWithEveryOutputWritten) {
  const fs::path ds = Simulate();
  const auto [data_port, position_port] = FreeUdpPorts();
  Devices devices;
  std::unique_ptr<Background> stream = Stream(ds, data_port, position_port, &devices);
  ASSERT_FALSE(devices.gnss.empty() || devices.imu.empty()) << ReadText(dir_ / "stream.err");
  const fs::path live = dir_ / "live";
  std::vector<std::string> args;
  std::stringstream split(LiveArgs(devices, data_port, position_port, live));
  for (std::string a; split >> a;) args.push_back(a);
  Background run(args, dir_ / "live.err");
  ASSERT_TRUE(run.running());
  // Status lines come once a second: wait for the third, then Ctrl-C.
  int status_lines = 0;
  while (status_lines < 3) {
    const std::string line = run.ReadLine(10.0);
    ASSERT_FALSE(line.empty()) << ReadText(dir_ / "live.err");
    if (line.rfind("live ", 0) == 0) ++status_lines;
  }
  EXPECT_FALSE(fs::exists(live)) << "RUN must appear only when the run ends";
  run.Signal(SIGINT);
  ASSERT_EQ(run.Wait(20.0 * TimeScale()), 0) << ReadText(dir_ / "live.err");
  for (const char* f :
       {"trajectory.tum", "trajectory_online.tum", "trajectory_odometry.tum", "timing.csv",
        "status.csv", "gps.csv", "origin.yaml", "map.pcd", "live.yaml"}) {
    EXPECT_TRUE(fs::is_regular_file(live / f)) << f;
  }
  EXPECT_GE(ReadTum((live / "trajectory.tum").string()).size(), 10u);
  EXPECT_EQ(YAML::LoadFile((live / "live.yaml").string())["ended"].as<std::string>(), "signal");
  for (const fs::directory_entry& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  }
  stream->Signal(SIGTERM);
  EXPECT_EQ(stream->Wait(5.0), 0);
}

// The same streams from the dataset's files (lidar.pcap, imu.lpbus, gnss.nmea) through the live
// path without a clock to estimate: the pcap's capture times and the IMU counter's zero are
// exact, so only the wire format's rounding is left. The fixes' velocities are not fed back
// into the odometry here (gps.velocity_aiding): the estimate it is compared with has no GPS.
TEST_F(LiveHil, RecordedStreamsThroughTheLivePath) {
  const fs::path ds = Simulate();
  const Result est =
      Galio("estimate " + ds.string() + " --no-gps --out " + (dir_ / "est").string());
  ASSERT_EQ(est.status, 0) << est.output;
  const YAML::Node meta = YAML::LoadFile((ds / "meta.yaml").string());
  const double zero = ParseIso8601Utc(meta["start_time_utc"].as<std::string>()) +
                      meta["device_streams"]["imu"]["clock_offset_s"].as<double>();
  char set[128];
  std::snprintf(set, sizeof set, " --set live.clock.imu_log_counter_zero_utc_s=%.6f", zero);
  const fs::path live = dir_ / "live";
  const Result r = Galio("live --lidar " + (ds / "lidar.pcap").string() + " --imu " +
                         (ds / "imu.lpbus").string() + " --gnss " + (ds / "gnss.nmea").string() +
                         set + " --set gps.velocity_aiding=false --out " + live.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(
      YAML::LoadFile((live / "live.yaml").string())["ended"].as<std::string>().find("lidar.pcap"),
      std::string::npos);
  const Trajectory recorded = ReadTum((dir_ / "est" / "trajectory.tum").string());
  const Trajectory replayed = ReadTum((live / "trajectory.tum").string());
  EXPECT_EQ(replayed.size(), recorded.size());  // every revolution, none lost
  const PoseDifference d = Compare(recorded, replayed);
  std::printf(
      "files through live vs estimate over %zu poses: position max %.2f mm mean %.2f mm, "
      "rotation max %.4f deg\n",
      d.poses, 1e3 * d.max_m, 1e3 * d.mean_m, d.max_deg);
  // Ranges rounded to 2 mm (0.6 mm sd) and azimuths to 0.01 deg move the registrations by a
  // fraction of that; 2.1 mm max and 0.007 deg measured.
  EXPECT_LT(d.max_m, 0.004);
  EXPECT_LT(d.max_deg, 0.02);
}

// live --map: the recorded devices localised in a map of the same drive (built by galio
// estimate from its dataset): found, then tracked to the end, in the map's frame.
TEST_F(LiveHil, RecordedStreamsLocaliseInASavedMap) {
  const fs::path ds = Simulate();
  const Result est = Galio("estimate " + ds.string() + " --out " + (dir_ / "est").string());
  ASSERT_EQ(est.status, 0) << est.output;
  const YAML::Node meta = YAML::LoadFile((ds / "meta.yaml").string());
  const double zero = ParseIso8601Utc(meta["start_time_utc"].as<std::string>()) +
                      meta["device_streams"]["imu"]["clock_offset_s"].as<double>();
  char set[128];
  std::snprintf(set, sizeof set, " --set live.clock.imu_log_counter_zero_utc_s=%.6f", zero);
  const fs::path live = dir_ / "live";
  const Result r =
      Galio("live --lidar " + (ds / "lidar.pcap").string() + " --imu " +
            (ds / "imu.lpbus").string() + " --gnss " + (ds / "gnss.nmea").string() + set +
            " --map " + (dir_ / "est" / "map").string() + " --out " + live.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("map_found"), std::string::npos) << r.output;
  const Trajectory in_map = ReadTum((live / "trajectory_map.tum").string());
  const Trajectory mapped = ReadTum((dir_ / "est" / "trajectory.tum").string());
  ASSERT_GE(in_map.size(), mapped.size() - 5);
  // The same drive: where it is in the map is where the map's own session put it.
  const PoseDifference d = Compare(mapped, in_map);
  std::printf("live in the map vs the map's session over %zu poses: position max %.1f mm\n",
              d.poses, 1e3 * d.max_m);
  EXPECT_LT(d.max_m, 0.05);
  EXPECT_TRUE(fs::exists(live / "map_tracking.csv"));
}

TEST_F(LiveHil, MissingDeviceIsAnErrorNamingIt) {
  const std::string out = (dir_ / "run").string();
  const std::string lidar = " --lidar udp://127.0.0.1:" + std::to_string(FreeUdpPorts().first);
  const Result imu = Galio("live" + lidar + " --imu /dev/galio_no_such_imu --out " + out);
  EXPECT_EQ(imu.status, 2) << imu.output;
  EXPECT_NE(imu.output.find("/dev/galio_no_such_imu"), std::string::npos) << imu.output;
  EXPECT_FALSE(fs::exists(out));

  // Any existing IMU input gets us as far as the receiver.
  const fs::path log = dir_ / "imu.lpbus";
  std::ofstream(log) << "";
  const Result gnss = Galio("live" + lidar + " --imu " + log.string() +
                            " --set live.clock.imu_log_counter_zero_utc_s=0 --gnss "
                            "/dev/galio_no_such_gnss --out " +
                            out);
  EXPECT_EQ(gnss.status, 2) << gnss.output;
  EXPECT_NE(gnss.output.find("/dev/galio_no_such_gnss"), std::string::npos) << gnss.output;
  EXPECT_FALSE(fs::exists(out));

  const Result pcap =
      Galio("live --lidar " + (dir_ / "none.pcap").string() + " --imu " + log.string() +
            " --set live.clock.imu_log_counter_zero_utc_s=0 --out " + out);
  EXPECT_EQ(pcap.status, 2) << pcap.output;
  EXPECT_NE(pcap.output.find("none.pcap"), std::string::npos) << pcap.output;

  const Result url = Galio("live --lidar udp://localhost --imu " + log.string() + " --out " + out);
  EXPECT_EQ(url.status, 2) << url.output;
  EXPECT_NE(url.output.find("udp://localhost"), std::string::npos) << url.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace galio
