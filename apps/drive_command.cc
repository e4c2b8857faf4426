#include "apps/drive_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "apps/config_loading.h"
#include "apps/map_localization.h"
#include "apps/option_checks.h"
#include "apps/progress_bar.h"
#include "apps/stop_signal.h"
#include "closed_loop/closed_loop_run.h"
#include "closed_loop/junit_xml.h"
#include "closed_loop/scenario.h"
#include "common/input_error.h"
#include "common/stop_request.h"
#include "common/stopwatch.h"

namespace galio {
namespace {

namespace fs = std::filesystem;

struct DriveOptions {
  std::string scenario;  // a scenario file
  std::string suite;     // a folder of scenario files
  std::string junit;
  std::string scene = "industrial";
  std::optional<uint64_t> seed;
  double duration_s = 0;
  std::string out_dir, record_dir;
  std::string config_file;
  std::vector<std::string> sets;
  bool overwrite = false;
  bool no_map = false;
  bool quiet = false;
  bool print_config = false;
  int threads = 0;
  std::string map_dir;
};

void PrintSummary(const std::string& out_dir, const std::string& record_dir,
                  const DriveSummary& s) {
  std::printf("run: %s (report.md, drive.json, controller.csv, truth.tum, the estimate's files)\n",
              out_dir.c_str());
  if (!record_dir.empty()) std::printf("recording: %s\n", record_dir.c_str());
  std::printf("drive: %s; %.0f %% of the route\n",
              s.completed ? "completed" : ("ended: " + s.ended_because).c_str(),
              100.0 * s.route_fraction);
  if (s.safe_stop) {
    std::printf("safe stop at t = %.2f s: %s\n", s.safe_stop_t, s.safe_stop_reason.c_str());
  }
  std::printf("cross-track error of the true car: mean %.3f m, max %.3f m\n", s.cross_track_mean_m,
              s.cross_track_max_m);
  std::printf("localisation the controller got, against the truth: mean %.3f m, max %.3f m\n",
              s.localization_mean_m, s.localization_max_m);
  std::printf("closest approach to an obstacle: %.2f m (%s)%s\n", s.clearance_min_m,
              s.closest_obstacle.c_str(), s.collision ? ": COLLISION" : "");
  std::printf(
      "estimator: %d revolutions (%d skipped), %.1f / %.1f ms median / p99; simulated %.1f s in "
      "%.1f s: %.1fx real time\n",
      s.revolutions, s.skipped_revolutions, s.median_ms, s.p99_ms, s.simulated_s, s.wall_s,
      s.simulated_s / std::max(1e-9, s.wall_s));
}

// The command line's parameters on top of the request's own.
void ApplyOptions(const DriveOptions& o, DriveRequest* r) {
  ParamSet params = ParamSet::Of(&r->config);
  LoadParams(o.config_file, o.sets, &params);
  r->record_dir = o.record_dir;
  r->overwrite = o.overwrite;
  r->map = ReadMapForRun(o.map_dir);
  r->map_dir = o.map_dir;
  if (o.no_map) r->write_map = false;
  r->quiet = o.quiet;
  r->threads = o.threads > 0 ? o.threads
                             : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

DriveSummary Drive(const DriveRequest& r, const std::string& title, bool quiet) {
  ProgressBar bar("drive " + title, !quiet);
  const DriveSummary s = RunClosedLoop(r, [&](double f) { bar.Update("drive", f); });
  bar.Finish();
  return s;
}

std::string Verdict(const DriveSummary& s) {
  if (s.passed) return "PASS";
  std::string text = "FAIL:";
  for (const std::string& c : s.failed_criteria) text += " " + c + ";";
  return text;
}

// One scenario file; throws CriteriaFailed when it misses a criterion.
void RunScenarioFile(const DriveOptions& o) {
  Scenario scenario = LoadScenario(o.scenario);
  if (o.seed) scenario.seed = *o.seed;
  DriveRequest r = ScenarioRequest(scenario);
  ApplyOptions(o, &r);
  r.out_dir = o.out_dir;
  const DriveSummary s = Drive(r, scenario.name, o.quiet);
  if (!o.quiet) PrintSummary(o.out_dir, o.record_dir, s);
  std::printf("scenario %s: %s (%s/verdict.json)\n", scenario.name.c_str(), Verdict(s).c_str(),
              o.out_dir.c_str());
  if (!s.passed) throw CriteriaFailed("scenario " + scenario.name + " missed its criteria");
}

std::vector<std::string> ScenarioFiles(const std::string& dir) {
  if (!fs::is_directory(dir)) throw ConfigError("--suite " + dir + ": not a folder");
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw ConfigError("--suite " + dir + ": no scenario file (*.yaml)");
  return files;
}

SuiteCase RunSuiteCase(const DriveOptions& o, const std::string& file, bool* bad_input) {
  SuiteCase c;
  c.name = fs::path(file).stem().string();
  c.classname = "closed_loop";
  const auto start = WallClock::now();
  try {
    Scenario scenario = LoadScenario(file);
    if (o.seed) scenario.seed = *o.seed;
    c.name = scenario.name;
    c.classname = "closed_loop." + scenario.scene;
    DriveRequest r = ScenarioRequest(scenario);
    DriveOptions each = o;
    each.record_dir.clear();
    each.quiet = true;
    ApplyOptions(each, &r);
    r.out_dir = (fs::path(o.out_dir) / scenario.name).string();
    const DriveSummary s = RunClosedLoop(r, {});
    c.outcome = s.passed ? SuiteCase::Outcome::kPass : SuiteCase::Outcome::kFail;
    c.output = Verdict(s) + " (" + r.out_dir + "/report.md)";
    if (!s.passed) c.message = c.output;
  } catch (const RunInterrupted&) {
    throw;
  } catch (const InputError& e) {
    c.outcome = SuiteCase::Outcome::kError;
    c.message = e.what();
    *bad_input = true;
  } catch (const std::exception& e) {
    c.outcome = SuiteCase::Outcome::kError;
    c.message = e.what();
  }
  c.time_s = SecondsSince(start);
  return c;
}

// Every scenario of the folder in turn (one failing does not stop the others), then the JUnit
// XML. Exit status: 2 if a scenario could not run for bad input, else 1 for another error,
// else 3 if one missed its criteria.
void RunSuite(const DriveOptions& o) {
  const std::vector<std::string> files = ScenarioFiles(o.suite);
  fs::create_directories(o.out_dir);
  std::vector<SuiteCase> cases;
  bool bad_input = false;
  for (const std::string& file : files) {
    ThrowIfStopRequested();
    cases.push_back(RunSuiteCase(o, file, &bad_input));
    const SuiteCase& c = cases.back();
    const char* outcome = c.outcome == SuiteCase::Outcome::kPass   ? "pass"
                          : c.outcome == SuiteCase::Outcome::kFail ? "FAIL"
                                                                   : "ERROR";
    std::printf("%-32s %-5s %6.1f s  %s\n", c.name.c_str(), outcome, c.time_s,
                c.outcome == SuiteCase::Outcome::kPass ? "" : c.message.c_str());
    std::fflush(stdout);
  }
  if (!o.junit.empty()) {
    const std::string tmp = o.junit + ".tmp";
    std::ofstream(tmp) << JunitXml("galio closed loop", cases);
    fs::rename(tmp, o.junit);
  }
  int failed = 0, errors = 0;
  for (const SuiteCase& c : cases) {
    failed += c.outcome == SuiteCase::Outcome::kFail;
    errors += c.outcome == SuiteCase::Outcome::kError;
  }
  std::printf("suite: %zu scenarios, %zu passed, %d failed, %d errors\n", cases.size(),
              cases.size() - failed - errors, failed, errors);
  if (bad_input) throw ConfigError("a scenario could not run for bad input (see above)");
  if (errors > 0) throw std::runtime_error(std::to_string(errors) + " scenarios could not run");
  if (failed > 0) throw CriteriaFailed(std::to_string(failed) + " scenarios missed their criteria");
}

void RunScene(const DriveOptions& o) {
  DriveRequest r;
  r.scene = o.scene;
  r.seed = o.seed.value_or(1);
  r.duration_s = o.duration_s;
  r.out_dir = o.out_dir;
  ApplyOptions(o, &r);
  const DriveSummary s = Drive(r, o.scene, o.quiet);
  if (!o.quiet) PrintSummary(o.out_dir, o.record_dir, s);
}

void Run(const DriveOptions& o) {
  if (o.print_config) {
    DriveRequest r;
    ParamSet params = ParamSet::Of(&r.config);
    LoadParams(o.config_file, o.sets, &params);
    std::cout << params.Describe();
    return;
  }
  if (o.out_dir.empty()) throw ConfigError("--out DIR is required");
  if (!o.scenario.empty() && !o.suite.empty()) {
    throw ConfigError("give a SCENARIO file or --suite DIR, not both");
  }
  if (!o.junit.empty() && o.suite.empty()) throw ConfigError("--junit needs --suite DIR");
  if (!o.suite.empty()) {
    if (!o.record_dir.empty()) throw ConfigError("--record takes one drive, not a --suite");
    RunSuite(o);
  } else if (!o.scenario.empty()) {
    RunScenarioFile(o);
  } else {
    RunScene(o);
  }
}

}  // namespace

void AddDriveCommand(CLI::App* app) {
  auto options = std::make_shared<DriveOptions>();
  CLI::App* cmd = app->add_subcommand(
      "drive",
      "Closed loop: the car steers on galio's estimate (a scenario file, a --suite of them, or "
      "a --scene); exits 3 when a scenario misses its criteria");
  cmd->add_option("scenario", options->scenario, "scenario file (scenarios/*.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--suite", options->suite, "run every scenario file (*.yaml) of this folder");
  cmd->add_option("--junit", options->junit, "with --suite: write the results as JUnit XML");
  cmd->add_option("--scene", options->scene,
                  "without a scenario: industrial | harbor | block | a scene YAML file")
      ->capture_default_str();
  cmd->add_option("--seed", options->seed, "random seed (overrides the scenario's)");
  cmd->add_option("--duration", options->duration_s,
                  "without a scenario: simulated seconds (default: the whole route)")
      ->check(FiniteNonNegative());
  cmd->add_option("--out", options->out_dir, "output run folder (a folder of runs for --suite)");
  cmd->add_option("--map", options->map_dir,
                  "localise in this saved map (RUN/map of an earlier run); the car steers on it");
  cmd->add_option("--record", options->record_dir,
                  "also write the drive as a dataset (replays with galio estimate)");
  cmd->add_option("--config", options->config_file,
                  "YAML file of parameters (sim.*, estimator.*, closed_loop.*)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", options->sets, "override a parameter: key=value (repeatable)");
  cmd->add_option("--threads", options->threads,
                  "ray-casting threads (default: all cores); the drive is identical for any count")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--overwrite", options->overwrite, "replace RUN (and the recording) if they exist");
  cmd->add_flag("--no-map", options->no_map, "do not build map.pcd (scenarios never do)");
  cmd->add_flag("--quiet", options->quiet, "no progress bar, messages or summary");
  cmd->add_flag("--print-config", options->print_config,
                "print every parameter with its value, unit and range, then exit");
  cmd->callback([options] {
    const InterruptOnSignal interrupt;
    Run(*options);
  });
}

}  // namespace galio
