#pragma once
// `fleetform sweep STUDY [-o DIR] [--jobs N] [--resume] [--quiet]`: a study over many runs, on
// every core, or over MPI ranks under mpirun.
#include <string>

namespace fleetform::cli {

struct SweepArgs {
  std::string study;
  std::string output_dir;  // default out/<study name>/
  int jobs = 0;            // 0: every core
  bool resume = false;
  bool quiet = false;
  bool no_figures = false;
};

/// Runs the study; returns the exit status (0 all runs ok, 3 some runs failed or diverged,
/// 2 a bad study or an output folder it cannot use, 4 an output file that cannot be written,
/// 130 / 143 interrupted by SIGINT / SIGTERM).
int command_sweep(const SweepArgs& args);

/// True when this process was started by mpirun with more than one rank.
bool under_mpi(int argc, char** argv);

}  // namespace fleetform::cli
