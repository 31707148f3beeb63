#include "sweep_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "fleetform/plot/study_plots.hpp"
#include "fleetform/study/study.hpp"
#ifdef FLEETFORM_WITH_MPI
#include "fleetform/cluster/mpi_study.hpp"
#endif

namespace fleetform::cli {
namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int signal) {
  g_signal = signal;
  g_stop.store(true);
}

void print_progress(const study::StudyProgress& p, bool enabled) {
  if (!enabled) return;
  const double fraction = p.total ? double(p.done) / p.total : 1.0;
  const double left = fraction > 0 ? p.elapsed_s * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "\r%zu/%zu runs done, %zu failed, %.0f s left   ", p.done, p.total, p.failed,
               left);
  std::fflush(stderr);
}

}  // namespace

bool under_mpi(int, char**) {
  // OpenMPI and MPICH export the world size to every rank they start.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(name)) return std::atoi(v) > 1;
  }
  return false;
}

int command_sweep(const SweepArgs& args) {
  study::Study s;
  try {
    s = study::load_study(args.study);
  } catch (const scenario::ScenarioError& e) {
    for (const scenario::Diagnostic& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
    std::cerr << fmt::format("fleetform: {} problem{} in the study\n", e.diagnostics().size(),
                             e.diagnostics().size() == 1 ? "" : "s");
    return 2;
  }
  study::StudyOptions options;
  options.output_dir = args.output_dir.empty() ? std::filesystem::path("out") / s.name
                                               : std::filesystem::path(args.output_dir);
  options.jobs = args.jobs;
  options.resume = args.resume;
  options.stop = &g_stop;
  const bool bar = !args.quiet && isatty(2);
  options.on_progress = [bar](const study::StudyProgress& p) { print_progress(p, bar); };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  study::StudyResult result;
  bool writer = true;  // this process wrote the outputs (MPI: rank 0)
  try {
#ifdef FLEETFORM_WITH_MPI
    if (under_mpi(0, nullptr)) {
      result = cluster::run_study_mpi(s, options, &writer);
    } else {
      result = study::run_study(s, options);
    }
#else
    result = study::run_study(s, options);
#endif
  } catch (const scenario::ScenarioError& e) {
    for (const scenario::Diagnostic& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
    std::cerr << fmt::format("fleetform: {} problem{} in the study\n", e.diagnostics().size(),
                             e.diagnostics().size() == 1 ? "" : "s");
    return 2;
  }
  if (bar) std::fprintf(stderr, "\r%70s\r", "");
  if (!writer) return 0;
  if (!args.no_figures && !result.interrupted) {
    plot::render_study_plots(options.output_dir);
  }
  if (!args.quiet) {
    std::cout << fmt::format("fleetform: study {}: {} runs ({} resumed), {} not ok; wrote {}\n",
                             s.name, result.plan.runs.size(), result.resumed, result.failed,
                             options.output_dir.string());
  }
  if (result.interrupted) {
    std::cerr << fmt::format(
        "fleetform: interrupted after {} of {} runs; `fleetform sweep {} -o {} --resume` "
        "finishes the study\n",
        result.records.size(), result.plan.runs.size(), args.study, options.output_dir.string());
    return g_signal == SIGTERM ? 143 : 130;
  }
  return result.failed > 0 ? 3 : 0;
}

}  // namespace fleetform::cli
