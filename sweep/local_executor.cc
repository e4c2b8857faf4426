#include "sweep/local_executor.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/stop_request.h"

extern char** environ;

namespace galio {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The last `lines` lines of a file.
std::string Tail(const std::string& path, size_t lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (last.size() > lines) last.pop_front();
  }
  std::string out;
  for (const std::string& l : last) out += l + "\n";
  return out;
}

struct Child {
  SweepRun run;
  Clock::time_point start;
};

pid_t Spawn(const SweepSpec& spec, const SweepRun& run, const ExecutorOptions& o) {
  const std::string folder = RunFolder(o, run);
  fs::create_directories(folder);
  std::vector<std::string> args = {o.galio};
  for (const std::string& a : DriveArguments(spec, run)) args.push_back(a);
  args.insert(args.end(), {"--out", folder + "/run"});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  const std::string log = folder + "/log.txt";
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int err = posix_spawn(&pid, o.galio.c_str(), &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (err != 0) throw std::runtime_error("cannot start '" + o.galio + "': " + std::strerror(err));
  return pid;
}

}  // namespace

std::string RunFolder(const ExecutorOptions& o, const SweepRun& run) {
  return (fs::path(o.out_dir) / "runs" / run.id).string();
}

std::string RunResultPath(const ExecutorOptions& o, const SweepRun& run) {
  return RunFolder(o, run) + "/result.yaml";
}

RunResult CollectRun(const SweepSpec& spec, const SweepRun& run, const ExecutorOptions& o,
                     int wait_status, double wall_s, double peak_mb) {
  RunResult r;
  r.id = run.id;
  r.wall_s = wall_s;
  r.peak_mb = peak_mb;
  const std::string folder = RunFolder(o, run);
  if (WIFSIGNALED(wait_status)) {
    r.status = "crashed";
    r.exit_code = 128 + WTERMSIG(wait_status);
  } else {
    r.exit_code = WEXITSTATUS(wait_status);
    // 3: a closed-loop scenario missed a criterion: a measured run all the same.
    r.status = r.exit_code == 0 || r.exit_code == 3 ? "ok" : "failed";
  }
  if (r.status == "ok") {
    try {
      r.metrics = ReadDriveMetrics(folder + "/run/drive.json", spec.diverged_m);
    } catch (const std::exception& e) {
      r.status = "failed";
      r.log_tail = e.what();
    }
  }
  if (r.status != "ok") r.log_tail += Tail(folder + "/log.txt", 20);
  if (!o.keep) {
    fs::remove_all(folder + "/run");
    if (r.status == "ok") fs::remove(folder + "/log.txt");
  }
  WriteRunResult(RunResultPath(o, run), r);
  return r;
}

void RunLocally(const SweepSpec& spec, const std::vector<SweepRun>& runs, const ExecutorOptions& o,
                const RunFinished& finished) {
  std::map<pid_t, Child> running;
  size_t next = 0;
  const auto stop_all = [&running] {
    for (const auto& [pid, child] : running) kill(pid, SIGTERM);
    for (const auto& [pid, child] : running) waitpid(pid, nullptr, 0);
    running.clear();
  };
  try {
    while (next < runs.size() || !running.empty()) {
      while (next < runs.size() && static_cast<int>(running.size()) < o.jobs) {
        ThrowIfStopRequested();
        const pid_t pid = Spawn(spec, runs[next], o);
        running[pid] = {runs[next], Clock::now()};
        ++next;
      }
      int status = 0;
      rusage usage{};
      const pid_t pid = wait4(-1, &status, WNOHANG, &usage);
      if (pid <= 0) {
        ThrowIfStopRequested();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      const Child child = it->second;
      running.erase(it);
      const double wall = std::chrono::duration<double>(Clock::now() - child.start).count();
      // ru_maxrss is in kilobytes on Linux.
      finished(CollectRun(spec, child.run, o, status, wall, usage.ru_maxrss / 1024.0));
    }
  } catch (...) {
    stop_all();
    throw;
  }
}

}  // namespace galio
