// A sweep's runs as a Slurm job array, submitted and followed with Slurm's own tools: `sbatch
// --array=0-(N-1)%THROTTLE` of one task script that makes the task's run (the same `galio
// drive` command the local executor runs, in the same folder under OUT, which must be on a
// folder every node sees), `squeue` to follow it, `scancel` on a stop request. Each task
// leaves its exit status, wall time and peak memory (/usr/bin/time) beside its log; the
// results are collected as the local executor's, so runs.csv is the same.
#pragma once

#include <string>
#include <vector>

#include "sweep/local_executor.h"

namespace galio {

struct SlurmOptions {
  std::string partition;         // "": the cluster's default
  std::string time = "1:00:00";  // per task (sbatch --time)
  std::string mem = "4G";        // per task (sbatch --mem)
  int throttle = 0;              // tasks at once (0: ExecutorOptions::jobs)
  double poll_s = 1.0;           // [s] between looks at the tasks' results and the queue
};

// Throws std::runtime_error when sbatch fails (its message), RunInterrupted on a stop request
// (after scancel). A task that ends without a result (killed by Slurm, a node lost) is
// recorded as failed.
void RunOnSlurm(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                const ExecutorOptions& options, const SlurmOptions& slurm,
                const RunFinished& finished);

}  // namespace galio
