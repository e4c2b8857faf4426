// The `galio` command line: one subcommand per job. Errors in the user's input (options and
// their values, config files, scene files, datasets, logs: InputError) exit with status 2 and a
// message naming the problem; failures while running (writing the output, faults of the
// program) exit with status 1. A batch run stopped by SIGINT or SIGTERM (RunInterrupted) exits
// with 128 + the signal's number, 130 or 143, as a shell reports a process the signal ended.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "apps/decode_command.h"
#include "apps/drive_command.h"
#include "apps/estimate_command.h"
#include "apps/evaluate_command.h"
#include "apps/live_command.h"
#include "apps/map_command.h"
#include "apps/run_command.h"
#include "apps/simulate_command.h"
#include "apps/stream_command.h"
#include "apps/sweep_command.h"
#include "common/input_error.h"
#include "common/stop_request.h"

namespace {

int Interrupted(const galio::RunInterrupted& e) {
  std::fprintf(stderr, "galio: %s: the run stopped and its partial output was removed\n", e.what());
  return 128 + e.signal_number();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"galio: GPS-aided LiDAR-inertial state estimation and map building"};
  app.require_subcommand(1);
  galio::AddSimulateCommand(&app);
  galio::AddEstimateCommand(&app);
  galio::AddEvaluateCommand(&app);
  galio::AddDecodeCommand(&app);
  galio::AddRunCommand(&app);
  galio::AddStreamCommand(&app);
  galio::AddLiveCommand(&app);
  galio::AddDriveCommand(&app);
  galio::AddSweepCommand(&app);
  galio::AddMapCommand(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const galio::RunInterrupted& e) {
    return Interrupted(e);
  } catch (const galio::CriteriaFailed& e) {
    std::fprintf(stderr, "galio: %s\n", e.what());
    return 3;
  } catch (const galio::InputError& e) {
    std::fprintf(stderr, "galio: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    // A stop request that surfaced as another error (a read the signal cut short).
    if (const int s = galio::StopSignalNumber()) return Interrupted(galio::RunInterrupted(s));
    std::fprintf(stderr, "galio: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
