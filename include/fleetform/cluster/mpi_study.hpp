#pragma once
// A study over the ranks of an MPI job (`mpirun -n N fleetform sweep STUDY -o DIR`): rank 0 hands
// out runs one at a time as ranks become free (so long runs don't stall the rest), collects the
// results and writes the same files as a local run_study; the other ranks run simulations.
#include "fleetform/study/study.hpp"

namespace fleetform::cluster {

/// Initialises MPI if needed (and finalises it on return if it did). On rank 0 returns the
/// result and sets *writer = true; on the other ranks returns an empty result with
/// *writer = false. With a single rank it is run_study. options.jobs is ignored (one run per
/// rank at a time). @throws like study::run_study (on every rank, for an invalid study).
study::StudyResult run_study_mpi(const study::Study& study, const study::StudyOptions& options,
                                 bool* writer);

}  // namespace fleetform::cluster
