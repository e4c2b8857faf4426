#include "apps/sweep_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "apps/progress_bar.h"
#include "apps/stop_signal.h"
#include "common/params.h"
#include "sweep/local_executor.h"
#include "sweep/slurm_executor.h"
#include "sweep/sweep_report.h"
#include "sweep/sweep_results.h"
#include "sweep/sweep_runs.h"
#include "sweep/sweep_spec.h"

#ifndef GALIO_VERSION
#define GALIO_VERSION "unknown"
#endif

namespace galio {
namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  std::string spec;
  std::string out_dir;
  std::string executor = "local";
  int jobs = 0;
  SlurmOptions slurm;
  bool keep = false;
};

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// OUT holds this sweep's spec (a copy) and galio's version; a folder with another spec is not
// this sweep's and is refused rather than mixed.
void PrepareOutput(const SweepOptions& o) {
  const std::string spec_text = ReadText(o.spec);
  const std::string copy = o.out_dir + "/spec.yaml";
  if (fs::exists(copy) && ReadText(copy) != spec_text) {
    throw ConfigError("--out " + o.out_dir + " holds another sweep (its spec.yaml differs from " +
                      o.spec + "): choose another folder");
  }
  fs::create_directories(o.out_dir + "/runs");
  WriteFileAtomically(copy, spec_text);
  WriteFileAtomically(o.out_dir + "/version.txt", std::string("galio ") + GALIO_VERSION + "\n");
}

std::string Eta(double seconds) {
  char text[32];
  if (!(seconds >= 0) || seconds > 1e6) return "?";
  std::snprintf(text, sizeof(text), "%d:%02d", static_cast<int>(seconds) / 60,
                static_cast<int>(seconds) % 60);
  return text;
}

void Run(const SweepOptions& o) {
  if (o.spec.empty()) throw ConfigError("SPEC is required");
  if (o.out_dir.empty()) throw ConfigError("--out DIR is required");
  const SweepSpec spec = LoadSweepSpec(o.spec);  // every error before anything runs
  const std::vector<SweepRun> runs = ExpandRuns(spec);
  PrepareOutput(o);
  ExecutorOptions ex;
  ex.jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ex.galio = fs::read_symlink("/proc/self/exe").string();
  ex.out_dir = o.out_dir;
  ex.keep = o.keep;
  // Resume: finished runs are kept; failed ones and missing ones are (re)made.
  std::map<std::string, RunResult> results;
  std::vector<SweepRun> to_run;
  for (const SweepRun& r : runs) {
    const std::optional<RunResult> done = ReadRunResult(RunResultPath(ex, r));
    if (done && done->status == "ok") {
      results[r.id] = *done;
    } else {
      to_run.push_back(r);
    }
  }
  std::printf("sweep %s: %zu runs, %zu finished before, %zu to run on %d jobs\n", spec.name.c_str(),
              runs.size(), results.size(), to_run.size(), ex.jobs);
  std::fflush(stdout);
  ProgressBar bar("sweep " + spec.name);
  const auto start = std::chrono::steady_clock::now();
  int finished = 0, failed = 0;
  const RunFinished on_finished = [&](const RunResult& r) {
    results[r.id] = r;
    ++finished;
    if (r.status != "ok") ++failed;
    WriteRunsCsv(o.out_dir + "/runs.csv", spec, runs, results);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double eta = elapsed / finished * (static_cast<double>(to_run.size()) - finished);
    bar.Update(std::to_string(finished) + "/" + std::to_string(to_run.size()) + ", " +
                   std::to_string(failed) + " failed, ETA " + Eta(eta),
               static_cast<double>(finished) / std::max<size_t>(1, to_run.size()));
  };
  if (o.executor == "slurm") {
    RunOnSlurm(spec, to_run, ex, o.slurm, on_finished);
  } else {
    RunLocally(spec, to_run, ex, on_finished);
  }
  bar.Finish();
  WriteRunsCsv(o.out_dir + "/runs.csv", spec, runs, results);
  WriteSummaryCsv(o.out_dir + "/summary.csv", spec, runs, results);
  WriteSweepReport(o.out_dir, spec, runs, results);
  int not_ok = 0;
  for (const auto& [id, r] : results) not_ok += r.status != "ok";
  std::printf(
      "sweep %s: %zu of %zu runs finished, %d failed (%s/runs.csv, summary.csv, report.md)\n",
      spec.name.c_str(), results.size() - not_ok, runs.size(), not_ok, o.out_dir.c_str());
  if (not_ok > 0) {
    throw std::runtime_error(std::to_string(not_ok) +
                             " runs failed (their status and log tail are in runs/ID/result.yaml; "
                             "the same command again retries them)");
  }
}

}  // namespace

void AddSweepCommand(CLI::App* app) {
  auto options = std::make_shared<SweepOptions>();
  CLI::App* cmd = app->add_subcommand(
      "sweep", "Sensor-noise sweep: many simulated runs over parameter axes, seeds and scenes");
  cmd->add_option("spec", options->spec, "sweep specification (sweeps/*.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out_dir,
                  "the sweep's folder (runs.csv, summary.csv, report.md)");
  cmd->add_option("--executor", options->executor,
                  "where the runs go: local (this machine) or slurm (a job array; --out on a "
                  "folder every node sees)")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  cmd->add_option("--jobs", options->jobs,
                  "concurrent runs (default: the number of cores; slurm: the array's throttle)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--partition", options->slurm.partition, "slurm: the partition");
  cmd->add_option("--time", options->slurm.time, "slurm: time per task (sbatch --time)")
      ->capture_default_str();
  cmd->add_option("--mem", options->slurm.mem, "slurm: memory per task (sbatch --mem)")
      ->capture_default_str();
  cmd->add_flag("--keep", options->keep, "keep each run's files (its drive's outputs and log)");
  cmd->callback([options] {
    const InterruptOnSignal interrupt;
    Run(*options);
  });
}

}  // namespace galio
