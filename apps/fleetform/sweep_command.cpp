#include "sweep_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "figure_files.hpp"
#include "fleetform/io/files.hpp"
#include "fleetform/plot/plot.hpp"
#include "fleetform/plot/study_plots.hpp"
#include "fleetform/study/study.hpp"
#ifdef FLEETFORM_WITH_MPI
#include "fleetform/cluster/mpi_study.hpp"
#endif

namespace fleetform::cli {
namespace {

constexpr int kExitBadInput = 2;  // a bad study, or a folder that another sweep uses
constexpr int kExitRunsFailed = 3;
constexpr int kExitWriteFailed = 4;
constexpr int kExitError = 1;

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

namespace {

/// This process's MPI rank as mpirun exported it (0 when not under MPI): only rank 0 prints, so
/// that a diagnostic appears once and not once per rank.
int mpi_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK"}) {
    if (const char* v = std::getenv(name)) return std::atoi(v);
  }
  return 0;
}

int print_problems(const scenario::ScenarioError& e, bool speak) {
  if (speak) {
    for (const scenario::Diagnostic& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
    std::cerr << fmt::format("fleetform: {} problem{} in the study\n", e.diagnostics().size(),
                             e.diagnostics().size() == 1 ? "" : "s");
  }
  return kExitBadInput;
}

int interrupt_status() {
  return g_signal == SIGTERM ? 143 : 130;
}

/// Draws plots/ and checks every figure; an incomplete one is removed (none is left empty).
/// @throws like plot::check_figures, or what the plotting library throws.
void draw_study_figures(const std::filesystem::path& dir, int jobs) {
  try {
    plot::check_figures(plot::render_study_plots(dir, jobs));
  } catch (const std::exception&) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir / "plots", ec)) {
      if (entry.is_regular_file(ec) && !plot::looks_complete(entry.path())) {
        std::filesystem::remove(entry.path(), ec);
      }
    }
    throw;
  }
}

}  // namespace

int command_sweep(const SweepArgs& args) {
  const bool speak = mpi_rank() == 0;
  study::Study s;
  try {
    s = study::load_study(args.study);
  } catch (const scenario::ScenarioError& e) {
    return print_problems(e, speak);
  }
  study::StudyOptions options;
  if (args.output_dir.empty()) {
    // The rule of `fleetform run`: the name as one safe folder name under out/.
    const std::string folder = io::safe_path_component(s.name);
    if (folder.empty()) {
      if (speak) {
        std::cerr << fmt::format(
            "fleetform: the study's `name` (\"{}\") leaves no usable folder name for "
            "out/<name>; use letters, digits, '.', '_' or '-' in `name`, or choose the folder "
            "with -o DIR\n",
            s.name);
      }
      return kExitBadInput;
    }
    options.output_dir = std::filesystem::path("out") / folder;
  } else {
    options.output_dir = args.output_dir;
  }
  options.jobs = args.jobs;
  options.resume = args.resume;
  options.stop = &g_stop;
  const bool bar = !args.quiet && isatty(2) && speak;
  options.on_progress = [bar](const study::StudyProgress& p) { print_progress(p, bar); };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  const std::string dir = options.output_dir.string();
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
    return print_problems(e, speak);
  } catch (const study::PlanningStopped&) {
    if (speak) std::cerr << "fleetform: interrupted while planning the study; nothing was run\n";
    return interrupt_status();
  } catch (const study::StudyFolderError& e) {
    if (speak) std::cerr << "fleetform: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    if (bar) std::fprintf(stderr, "\r%70s\r", "");
    std::cerr << fmt::format(
        "fleetform: {}; the runs finished until then are in {}/results.journal (`fleetform sweep "
        "{} -o {} --resume` goes on from them)\n",
        e.what(), dir, args.study, dir);
    return is_write_failure(e) ? kExitWriteFailed : kExitError;
  }
  if (bar) std::fprintf(stderr, "\r%70s\r", "");
  if (!writer) return 0;
  if (result.interrupted) {
    std::cerr << fmt::format(
        "fleetform: interrupted after {} of {} runs; their results are in {}; `fleetform sweep "
        "{} -o {} --resume` finishes the study\n",
        result.records.size(), result.plan.runs.size(), dir, args.study, dir);
    return interrupt_status();
  }
  // A signal after the last run (while the files were written, or while the figures are drawn):
  // the files are complete; the figures are skipped or left as drawn so far (each complete).
  auto stopped_after_runs = [&] {
    std::cerr << fmt::format(
        "fleetform: interrupted after the study's runs had finished; results.csv, summary.csv and "
        "summary.json are complete in {}{}\n",
        dir,
        args.no_figures ? ""
                        : " (the figures may be missing: fleetform sweep --resume draws them)");
    return interrupt_status();
  };
  if (g_signal != 0) return stopped_after_runs();
  if (!args.no_figures) {
    try {
      // Under MPI the figures stay in this process: MPI libraries warn about (or break on) fork.
      draw_study_figures(options.output_dir, under_mpi(0, nullptr) ? 1 : options.jobs);
    } catch (const std::exception& e) {
      std::cerr << fmt::format(
          "fleetform: cannot draw the study's figures: {}; the study's files are complete in {}\n",
          e.what(), dir);
      return is_write_failure(e) ? kExitWriteFailed : kExitError;
    }
    if (g_signal != 0) return stopped_after_runs();
  }
  if (!args.quiet) {
    std::cout << fmt::format("fleetform: study {}: {} runs ({} resumed), {} not ok; wrote {}\n",
                             s.name, result.plan.runs.size(), result.resumed, result.failed, dir);
  }
  return result.failed > 0 ? kExitRunsFailed : 0;
}

}  // namespace fleetform::cli
