// Interrupted and killed runs leave nothing behind: SIGINT / SIGTERM during `galio estimate`
// and `galio simulate` remove the staging folder and exit 130 / 143; a staging folder that a
// killed run left is removed by the next run for the same target, one of a live process kept.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/cli_runner.h"

extern char** environ;

namespace galio {
namespace {
namespace fs = std::filesystem;
using test_cli::Galio;
using test_cli::Result;

// Starts galio with `args` (output to `log`) and returns its PID.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {"/bin/sh", "-c", ""};
  all[2] = "exec " + std::string(GALIO_BINARY);
  for (const std::string& a : args) all[2] += " " + a;
  all[2] += " >" + log.string() + " 2>&1";
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

int ExitStatus(pid_t pid) {
  int raw = 0;
  if (waitpid(pid, &raw, 0) != pid) return -1;
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -100 - WTERMSIG(raw);
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A PID that names no process: a child's, after it has been reaped.
pid_t DeadPid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}

class InterruptCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("galio_int_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Waits (up to 20 s) until `path` exists.
  static bool WaitFor(const fs::path& path) {
    for (int i = 0; i < 2000; ++i) {
      if (fs::exists(path)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  bool NoPartialOf(const std::string& name) const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.path().filename().string().rfind(name + ".partial-", 0) == 0) return false;
    }
    return true;
  }
  fs::path dir_;
};

TEST_F(InterruptCli, SigintDuringEstimateLeavesNoPartialFolderAndExits130) {
  const Result sim =
      Galio("simulate --scene block --duration 20 --no-render --out " + (dir_ / "data").string());
  ASSERT_EQ(sim.status, 0) << sim.output;
  const fs::path run = dir_ / "run";
  const pid_t pid = Spawn({"estimate", (dir_ / "data").string(), "--no-gps", "--out", run.string()},
                          dir_ / "log.txt");
  ASSERT_GT(pid, 0);
  const fs::path partial = dir_ / ("run.partial-" + std::to_string(pid));
  // Well inside the revolutions: the first rows of status.csv are written.
  ASSERT_TRUE(WaitFor(partial / "status.csv")) << ReadText(dir_ / "log.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = std::chrono::steady_clock::now();
  kill(pid, SIGINT);
  EXPECT_EQ(ExitStatus(pid), 130) << ReadText(dir_ / "log.txt");
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(stop_s, 1.0);  // one revolution's work, not the rest of the drive
  EXPECT_NE(ReadText(dir_ / "log.txt").find("interrupted by SIGINT"), std::string::npos);
  EXPECT_FALSE(fs::exists(run));
  EXPECT_TRUE(NoPartialOf("run"));
}

TEST_F(InterruptCli, SigtermDuringSimulateLeavesNoPartialFolderAndExits143) {
  const fs::path data = dir_ / "data";
  const pid_t pid = Spawn({"simulate", "--scene", "block", "--no-render", "--out", data.string()},
                          dir_ / "log.txt");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(WaitFor(dir_ / ("data.partial-" + std::to_string(pid)) / "lidar"));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(pid, SIGTERM);
  EXPECT_EQ(ExitStatus(pid), 143) << ReadText(dir_ / "log.txt");
  EXPECT_NE(ReadText(dir_ / "log.txt").find("interrupted by SIGTERM"), std::string::npos);
  EXPECT_FALSE(fs::exists(data));
  EXPECT_TRUE(NoPartialOf("data"));
}

TEST_F(InterruptCli, StalePartialOfADeadProcessIsRemovedOneOfALiveProcessKept) {
  const std::string dead = "data.partial-" + std::to_string(DeadPid());
  const std::string live = "data.partial-" + std::to_string(::getpid());  // this test runs
  const std::string dead_old = "data.partial-" + std::to_string(DeadPid()) + ".old";
  for (const std::string& name :
       {dead, live, dead_old, std::string("data.partial-12x"), std::string("data.partial-0"),
        std::string("other.partial-") + dead.substr(dead.rfind('-') + 1)}) {
    fs::create_directories(dir_ / name);
    std::ofstream(dir_ / name / "scan.pcd") << "left behind";
  }
  const Result r =
      Galio("simulate --scene block --duration 3 --no-render --out " + (dir_ / "data").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / dead));
  EXPECT_FALSE(fs::exists(dir_ / dead_old));
  EXPECT_TRUE(fs::exists(dir_ / live / "scan.pcd"));
  EXPECT_TRUE(fs::exists(dir_ / "data.partial-12x" / "scan.pcd"));
  EXPECT_TRUE(fs::exists(dir_ / "data.partial-0" / "scan.pcd"));
  EXPECT_TRUE(fs::exists(dir_ / ("other.partial-" + dead.substr(dead.rfind('-') + 1))));
  EXPECT_TRUE(fs::exists(dir_ / "data" / "meta.yaml"));
  EXPECT_NE(r.output.find("removed 2 partial folder(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(dead), std::string::npos) << r.output;
}

TEST_F(InterruptCli, StalePartialOfAKilledEstimateIsRemovedByTheNextEstimate) {
  // What a SIGKILLed `galio estimate` leaves: its staging folder, half written.
  const Result sim =
      Galio("simulate --scene block --duration 3 --no-render --out " + (dir_ / "data").string());
  ASSERT_EQ(sim.status, 0) << sim.output;
  const std::string stale = "run.partial-" + std::to_string(DeadPid());
  fs::create_directories(dir_ / stale);
  std::ofstream(dir_ / stale / "status.csv") << "t,status\n0.2,track";
  const Result r = Galio("estimate " + (dir_ / "data").string() + " --no-gps --no-map --out " +
                         (dir_ / "run").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / stale));
  EXPECT_TRUE(fs::exists(dir_ / "run" / "trajectory.tum"));
  EXPECT_TRUE(NoPartialOf("run"));
  EXPECT_NE(r.output.find("removed 1 partial folder(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(stale), std::string::npos) << r.output;
}

TEST_F(InterruptCli, NanDurationIsABadOptionValueForEveryCommand) {
  const std::string out = " --out " + (dir_ / "out").string();
  for (const std::string& command :
       std::vector<std::string>{"simulate --scene block", "estimate " + dir_.string(),
                                "run --scene block", "live --lidar x.pcap --imu y"}) {
    for (const char* value : {"nan", "inf", "-1"}) {
      const Result r = Galio(command + " --duration " + value + out);
      EXPECT_EQ(r.status, 2) << command << " " << value << ": " << r.output;
      EXPECT_NE(r.output.find("--duration"), std::string::npos) << command << ": " << r.output;
    }
  }
  EXPECT_EQ(Galio("evaluate --truth a --estimate b --max-gap nan").status, 2);
  EXPECT_EQ(Galio("stream " + dir_.string() + " --speed 0").status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// meta.yaml with one bad value; it is read first, so nothing else is needed.
class BadMetaCli : public InterruptCli {
 protected:
  Result EstimateWithMeta(const std::string& gravity, const std::string& translation,
                          const std::string& quaternion) {
    fs::create_directories(dir_ / "data");
    std::ofstream(dir_ / "data" / "meta.yaml")
        << "scene: x\ngravity_mps2: " << gravity << "\nextrinsics:\n  T_imu_lidar:\n"
        << "    translation: " << translation << "\n    quaternion_xyzw: " << quaternion << "\n";
    return Galio("estimate " + (dir_ / "data").string() + " --no-gps --out " +
                 (dir_ / "run").string());
  }
};

TEST_F(BadMetaCli, ImpossibleGravityQuaternionOrTranslationExit2NamingTheField) {
  struct Case {
    const char *gravity, *translation, *quaternion, *field;
  };
  for (const Case& c : {Case{"0", "[0, 0, 0]", "[0, 0, 0, 1]", "gravity_mps2"},
                        Case{"-9.81", "[0, 0, 0]", "[0, 0, 0, 1]", "gravity_mps2"},
                        Case{"9.81", "[0, 0, 0]", "[0, 0, 0, 0]", "quaternion_xyzw"},
                        Case{"9.81", "[0, 0, 0]", "[0, 0, 0.5, 0.5]", "quaternion_xyzw"},
                        Case{"9.81", "[0, .nan, 0]", "[0, 0, 0, 1]", "translation"}}) {
    const Result r = EstimateWithMeta(c.gravity, c.translation, c.quaternion);
    EXPECT_EQ(r.status, 2) << c.field << ": " << r.output;
    EXPECT_NE(r.output.find("meta.yaml"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.field), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "run"));
  }
  // A unit quaternion written to three decimals passes the meta.yaml checks (and fails later,
  // at imu.csv, which this dataset lacks).
  const Result r = EstimateWithMeta("9.81", "[0, 0, 0]", "[0, 0, 0.383, 0.924]");
  EXPECT_EQ(r.output.find("quaternion"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("imu.csv"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace galio
