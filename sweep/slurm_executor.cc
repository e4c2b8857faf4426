#include "sweep/slurm_executor.h"

#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <stdexcept>
#include <thread>

#include "common/stop_request.h"
#include "sweep/sweep_results.h"

namespace galio {
namespace {

namespace fs = std::filesystem;

// Single quotes for the shell.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// A command's standard output; throws with its output when it fails.
std::string Run(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((command + " 2>&1").c_str(), "r"), &pclose);
  if (!pipe) throw std::runtime_error("cannot run: " + command);
  std::string out;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof(buffer), pipe.get())) out.append(buffer, n);
  const int status = pclose(pipe.release());
  if (status != 0) throw std::runtime_error(command + " failed: " + out);
  return out;
}

// The task script: the task's line of the id list, its command, and its status file written
// last (whole, then renamed), so "exit" exists only once the run has ended.
std::string TaskScript(const std::string& ids, const std::string& runs_dir) {
  return "#!/bin/bash\n"
         "# A task of galio sweep's Slurm job array: the run on line SLURM_ARRAY_TASK_ID + 1.\n"
         "id=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " +
         Quote(ids) + ")\n" + "dir=" + Quote(runs_dir) +
         "/\"$id\"\n"
         "/usr/bin/time -o \"$dir/time.txt\" -f '%e %M' bash \"$dir/command.sh\" > "
         "\"$dir/log.txt\" "
         "2>&1\n"
         "code=$?\n"
         "echo \"$code $(cat \"$dir/time.txt\" 2>/dev/null)\" > \"$dir/exit.tmp\"\n"
         "mv \"$dir/exit.tmp\" \"$dir/exit\"\n";
}

}  // namespace

void RunOnSlurm(const SweepSpec& spec, const std::vector<SweepRun>& runs, const ExecutorOptions& o,
                const SlurmOptions& slurm, const RunFinished& finished) {
  if (runs.empty()) return;
  const fs::path dir = fs::path(o.out_dir) / "slurm";
  fs::create_directories(dir);
  const std::string ids = (dir / "ids.txt").string();
  std::string id_list;
  for (const SweepRun& r : runs) {
    const std::string folder = RunFolder(o, r);
    fs::create_directories(folder);
    fs::remove(folder + "/exit");
    std::string command = Quote(o.galio);
    for (const std::string& a : DriveArguments(spec, r)) command += " " + Quote(a);
    command += " --out " + Quote(folder + "/run");
    WriteFileAtomically(folder + "/command.sh", command + "\n");
    id_list += r.id + "\n";
  }
  WriteFileAtomically(ids, id_list);
  const std::string script = (dir / "task.sh").string();
  WriteFileAtomically(script, TaskScript(ids, (fs::path(o.out_dir) / "runs").string()));
  const int throttle = slurm.throttle > 0 ? slurm.throttle : o.jobs;
  std::string submit =
      "sbatch --parsable --job-name=galio-sweep --array=0-" + std::to_string(runs.size() - 1) +
      "%" + std::to_string(throttle) + " --output=" + Quote((dir / "%A_%a.out").string()) +
      " --time=" + Quote(slurm.time) + " --mem=" + Quote(slurm.mem) + " --cpus-per-task=1";
  if (!slurm.partition.empty()) submit += " --partition=" + Quote(slurm.partition);
  const std::string job = Run(submit + " " + Quote(script));
  const std::string job_id = job.substr(0, job.find_first_of(";\n"));
  std::set<size_t> pending;
  for (size_t i = 0; i < runs.size(); ++i) pending.insert(i);
  try {
    while (!pending.empty()) {
      ThrowIfStopRequested();
      std::this_thread::sleep_for(std::chrono::duration<double>(slurm.poll_s));
      // Whether any task of the job is still queued or running: asked before the results are
      // looked at, so a task that ended in between is found by the look.
      bool queued = false;
      try {
        queued = !Run("squeue -h -j " + job_id + " -o %i").empty();
      } catch (const std::runtime_error&) {
        queued = false;  // a job the controller has purged: ended
      }
      for (auto it = pending.begin(); it != pending.end();) {
        const SweepRun& r = runs[*it];
        const std::string exit = RunFolder(o, r) + "/exit";
        int code = -1;
        double wall = 0, peak_kb = 0;
        if (fs::exists(exit)) {
          std::ifstream(exit) >> code >> wall >> peak_kb;
        } else if (queued) {
          ++it;
          continue;
        }
        // A task that ended without its status file: Slurm killed it (time, memory, node).
        const int status = code >= 0 ? (code & 0xff) << 8 : (1 << 8);
        RunResult result = CollectRun(spec, r, o, status, wall, peak_kb / 1024.0);
        if (code < 0) {
          result.status = "failed";
          result.log_tail =
              "slurm: the task of job " + job_id + " ended without a result\n" + result.log_tail;
          WriteRunResult(RunResultPath(o, r), result);
        }
        finished(result);
        it = pending.erase(it);
      }
    }
  } catch (...) {
    std::system(("scancel " + job_id + " >/dev/null 2>&1").c_str());
    throw;
  }
}

}  // namespace galio
