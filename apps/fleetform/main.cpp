// fleetform: the command-line program, one user of the library (docs/scenario.md, docs/outputs.md).
// Exit status: 0 ok, 1 other error, 2 bad scenario or command line, 3 diverged, 4 an output file
// could not be written, 5 a navigating leader is stuck (no path), 130 / 143 stopped by SIGINT /
// SIGTERM.
//   fleetform run [SCENARIO] [-o DIR] [--set KEY=VALUE]... [--seed N] [--duration S] [--quiet]
//                 [--no-figures]
//                 [--ros2 [--ros-domain N] [--realtime FACTOR] [--ros-network]]
//   fleetform sweep STUDY [-o DIR] [--jobs N] [--resume] [--quiet] [--no-figures]
//   fleetform slam LOG [-o DIR] [--association known|nearest|jcbb] [--estimate-noise] ...
//   fleetform list [--studies] | show NAME | validate FILE [--set KEY=VALUE]...
//   fleetform plot DIR [--video [FILE]] [--gif [FILE]] [--fps N] [--speed X] [--video-size WxH]
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <variant>
#include <vector>

#include "figure_files.hpp"
#include "fleetform/common/simd.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/io/files.hpp"
#include "fleetform/io/staged_folder.hpp"
#include "fleetform/plot/plot.hpp"
#include "fleetform/scenario/document.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/run.hpp"
#include "fleetform/sim/run_folder_writer.hpp"
#include "fleetform/study/study.hpp"
#include "progress.hpp"
#include "ros2_option.hpp"
#include "set_option.hpp"
#include "slam_command.hpp"
#include "sweep_command.hpp"
#include "video_command.hpp"

namespace fs = fleetform::scenario;
namespace sim = fleetform::sim;
using fleetform::cli::is_write_failure;

namespace {

// Exit statuses (README.md): 128 + the signal number for a run stopped by SIGINT or SIGTERM.
constexpr int kExitError = 1;
constexpr int kExitBadInput = 2;  // a bad scenario or command line
constexpr int kExitDiverged = 3;
constexpr int kExitWriteFailed = 4;  // an output file could not be written
constexpr int kExitStuck = 5;        // a navigating leader found no path to its goal

// SIGINT / SIGTERM during `run`: the handler only records the signal; the run loop sees `g_stop`
// after the next log tick and stops there (sim::RunOptions::stop).
volatile std::sig_atomic_t g_signal = 0;
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
/// CLOCK_MONOTONIC time of the first signal, ns (read and written only by the handler).
std::atomic<std::int64_t> g_first_signal_ns{0};
static_assert(std::atomic<std::int64_t>::is_always_lock_free);

/// A repeat of the first signal within this time is the same request delivered twice (`timeout`
/// sends SIGINT to the process and to its group; a terminal's Ctrl-C goes to the whole group too).
constexpr std::int64_t kRepeatWindowNs = 1'000'000'000;

std::int64_t monotonic_ns() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe (POSIX)
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

void handle_stop_signal(int signal) {
  const std::int64_t now = monotonic_ns();
  if (g_signal == 0) {
    g_signal = signal;
    g_first_signal_ns.store(now, std::memory_order_relaxed);
    g_stop.store(true, std::memory_order_relaxed);
    return;
  }
  if (signal == g_signal &&
      now - g_first_signal_ns.load(std::memory_order_relaxed) < kRepeatWindowNs)
    return;  // the same request delivered twice
  // A second request: end at once by the signal's default action. Only async-signal-safe calls.
  constexpr char kMessage[] =
      "fleetform: second signal: stopped at once; unfinished files are left under names with "
      ".tmp-<pid> next to the output\n";
  [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  ::signal(signal, SIG_DFL);
  ::raise(signal);
}

/// The first SIGINT or SIGTERM asks the run to stop; a repeat of the same signal within 1 s is
/// ignored; a later (or a different) second one ends the program at once, leaving the output
/// folder as it was. A signal ignored when the program started (e.g. SIGINT of a background job)
/// stays ignored.
void install_stop_handlers() {
  for (const int signal : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (sigaction(signal, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction action {};
    action.sa_handler = handle_stop_signal;
    // Both signals blocked while the handler runs, so that it is never re-entered.
    sigemptyset(&action.sa_mask);
    sigaddset(&action.sa_mask, SIGINT);
    sigaddset(&action.sa_mask, SIGTERM);
    action.sa_flags = SA_RESTART;
    sigaction(signal, &action, nullptr);
  }
}

const char* signal_name(int signal) {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal";
}

/// `text` with control and non-ASCII bytes as \xNN, for messages.
std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f || c == '"' || c == '\\') {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::string format_value(const std::optional<double>& value, double scale = 1.0,
                         const char* unit = "") {
  if (!value || !std::isfinite(*value)) return "n/a";
  return fmt::format("{:.4g}{}", *value * scale, unit);
}

void print_summary(const fs::Scenario& sc, const sim::Metrics& m,
                   const std::filesystem::path& dir) {
  std::cout << fmt::format("fleetform: {} (seed {}) simulated {:.1f} s in {:.2f} s wall time\n",
                           sc.name, sc.seed, m.sim_time_s, m.wall_time_s);
  if (const auto& f = m.formation) {
    std::cout << fmt::format(
        "  formation: {} followers, radius {:.3f} m; time to formation {}; radius error rms {}, "
        "final max {}; spacing error final max {}; min distance {}; collisions {}\n",
        f->followers, f->target_radius_m, format_value(f->time_to_formation_s, 1.0, " s"),
        format_value(f->radius_error_rms_m, 100.0, " cm"),
        format_value(f->radius_error_final_max_m, 100.0, " cm"),
        format_value(f->spacing_error_final_max_m, 100.0, " cm"),
        format_value(f->min_robot_distance_m, 1.0, " m"), f->collisions);
  }
  std::cout << fmt::format("  tracking: rms {}, second half rms {}, final max {}\n",
                           format_value(m.tracking.rms_m, 100.0, " cm"),
                           format_value(m.tracking.rms_second_half_m, 100.0, " cm"),
                           format_value(m.tracking.final_max_m, 100.0, " cm"));
  if (const auto& s = m.slam) {
    std::cout << fmt::format(
        "  slam: pose rmse {}, heading rmse {}, mean NEES {}, landmarks mapped {}/{}\n",
        format_value(s->pose_rmse_m, 100.0, " cm"),
        format_value(s->heading_rmse_rad, 180.0 / fleetform::kPi, " deg"),
        format_value(s->nees_mean), s->landmarks_mapped, s->landmarks_true);
  }
  std::cout << fmt::format("  control: torque rms {}, saturation {}\n",
                           format_value(m.control.torque_rms_nm, 1.0, " N m"),
                           format_value(m.control.saturation_fraction, 100.0, " %"));
  std::cout << "  wrote " << dir.string() << "\n";
}

int print_diagnostics(const fs::ScenarioError& e) {
  for (const fs::Diagnostic& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
  std::cerr << fmt::format("fleetform: {} problem{} in the scenario\n", e.diagnostics().size(),
                           e.diagnostics().size() == 1 ? "" : "s");
  return kExitBadInput;
}

struct RunArgs {
  std::string scenario = fs::kDefaultScenario;
  std::string output_dir;
  std::optional<std::string> seed;  // parsed by parse_seed (CLI11 would wrap "-1")
  std::optional<double> duration;
  bool quiet = false;
  bool no_figures = false;
  int threads = 0;                // sim::SimulationOptions::threads: 0 = every core, 1 = serial
  std::string plant = "batched";  // sim::SimulationOptions::batched_plant: batched | scalar
  fleetform::cli::Ros2Args ros2;  // --ros2 and its options (docs/ros2.md)
  std::vector<std::string> sets;  // --set KEY=VALUE, in order
};

int command_list(bool studies) {
  if (studies) {
    for (const fleetform::study::BuiltinStudy& b : fleetform::study::builtin_studies()) {
      std::cout << fmt::format("{:<18} {}\n", b.name, b.description);
    }
    return 0;
  }
  for (const fs::BuiltinScenario& b : fs::builtin_scenarios()) {
    std::cout << fmt::format("{:<16} {}\n", b.name, b.description);
  }
  return 0;
}

/// A built-in scenario, else a built-in study, as YAML.
int command_show(const std::string& name) {
  if (const fs::BuiltinScenario* b = fs::find_builtin(name)) {
    std::cout << b->yaml;
    return 0;
  }
  if (const fleetform::study::BuiltinStudy* b = fleetform::study::find_builtin_study(name)) {
    std::cout << b->yaml;
    return 0;
  }
  std::cerr << "fleetform: no built-in scenario or study '" << name
            << "' (see `fleetform list` and `fleetform list --studies`)\n";
  return kExitBadInput;
}

int command_validate(const std::string& file, const std::vector<std::string>& sets) {
  try {
    fs::Scenario sc;
    if (sets.empty()) {
      sc = fs::load_scenario(file);  // read as written: every problem at its key's own mark
    } else {
      fs::ScenarioDocument doc = fs::ScenarioDocument::load(file);
      if (const auto error = fleetform::cli::apply_sets(doc, sets)) {
        std::cerr << "fleetform: " << *error << "\n";
        return kExitBadInput;
      }
      sc = doc.resolve();
    }
    std::cout << file << ": ok (" << sc.name << ")\n";
    return 0;
  } catch (const fs::ScenarioError& e) {
    return print_diagnostics(e);
  }
}

int command_plot(const std::string& dir) {
  const fleetform::plot::RunData run = fleetform::plot::load_run(dir);
  // The figures are drawn next to the folder and moved in, each file complete, when all are done.
  fleetform::io::StagedFolder staged(dir);
  fleetform::plot::draw_run_folder(run, staged.staging());
  staged.commit(fleetform::sim::figure_files());
  std::cout << "wrote " << (std::filesystem::path(dir) / "plots").string() << " and replay.html\n";
  return 0;
}

std::optional<std::uint64_t> parse_seed(const std::string& text) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  if (text.empty() || text[0] < '0' || text[0] > '9') return std::nullopt;
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

/// The scenario of `fleetform run` with --set, --seed and --duration applied (--duration after
/// every --set), or the exit status of a
/// bad command line or scenario (the problems printed).
std::variant<fs::Scenario, int> run_scenario_of(const RunArgs& args) {
  std::optional<std::uint64_t> seed;
  if (args.seed) {
    seed = parse_seed(*args.seed);
    if (!seed) {
      std::cerr << "fleetform: --seed must be an integer in [0, 2^64-1], not '"
                << printable(*args.seed) << "'\n";
      return kExitBadInput;
    }
  }
  if (args.duration && !(std::isfinite(*args.duration) && *args.duration > 0.0)) {
    std::cerr << "fleetform: --duration must be a finite number of seconds > 0\n";
    return kExitBadInput;
  }
  fs::Scenario sc;
  try {
    if (args.duration || !args.sets.empty()) {
      // Set in the document, so that what an override makes wrong (a fault after the new end) is
      // placed at its line in the scenario file, and a bad override is named as given.
      fs::ScenarioDocument doc = fs::ScenarioDocument::load(args.scenario);
      if (const auto error = fleetform::cli::apply_sets(doc, args.sets)) {
        std::cerr << "fleetform: " << *error << "\n";
        return kExitBadInput;
      }
      if (args.duration) {
        char text[32];
        const auto end = std::to_chars(text, text + sizeof text, *args.duration).ptr;  // exact
        doc.set("duration", std::string(text, end), "--duration " + std::string(text, end));
      }
      sc = doc.resolve();
    } else {
      sc = fs::load_scenario(args.scenario);
    }
  } catch (const fs::ScenarioError& e) {
    return print_diagnostics(e);
  }
  if (seed) sc.seed = *seed;
  return sc;
}

/// The run folder: -o DIR, or out/<name> when the name gives a safe folder name (else nothing,
/// the problem printed).
std::optional<std::filesystem::path> run_folder_of(const RunArgs& args, const fs::Scenario& sc) {
  if (!args.output_dir.empty()) return std::filesystem::path(args.output_dir);
  const std::string folder = fleetform::io::safe_path_component(sc.name);
  if (folder.empty()) {
    std::cerr << fmt::format(
        "fleetform: the scenario's `name` (\"{}\") leaves no usable folder name for out/<name>; "
        "use letters, digits, '.', '_' or '-' in `name`, or choose the folder with -o DIR\n",
        printable(sc.name));
    return std::nullopt;
  }
  return std::filesystem::path("out") / folder;
}

/// Reports a run that threw (not a diverging one: that is a result) and gives its exit status. A
/// failure before the swap (in the staging folder) leaves the run folder as it was.
int report_run_failure(const std::exception& e, const std::filesystem::path& dir) {
  const std::string staging_tag = ".tmp-" + std::to_string(getpid());
  const auto* write_error = dynamic_cast<const fleetform::io::WriteError*>(&e);
  const bool before_swap =
      write_error && write_error->path().string().find(staging_tag) != std::string::npos;
  std::string outcome;
  if (before_swap) {
    outcome = std::filesystem::exists(dir) ? "; " + dir.string() + " is unchanged"
                                           : "; " + dir.string() + " was not created";
  }
  std::cerr << "fleetform: " << e.what() << outcome << "\n";
  return is_write_failure(e) ? kExitWriteFailed : kExitError;
}

/// The exit status of a run that ended (finished, stopped or diverged), with its message.
int run_exit_status(const sim::RunResult& result, const std::filesystem::path& dir) {
  const int signal = g_signal;
  if (result.stopped()) {
    std::cerr << fmt::format(
        "fleetform: interrupted by {} at t = {:.2f} s; the results up to then are in {}\n",
        signal_name(signal), result.stopped_at_s, dir.string());
    return 128 + (signal != 0 ? signal : SIGINT);
  }
  if (result.diverged()) {
    std::cerr << "fleetform: " << result.message << " (results up to then are in " << dir.string()
              << ")\n";
    return kExitDiverged;
  }
  if (result.stuck()) {
    std::cerr << "fleetform: " << result.message << " (results up to then are in " << dir.string()
              << ")\n";
    return kExitStuck;
  }
  if (signal != 0) {
    std::cerr << fmt::format(
        "fleetform: interrupted by {} after the run had finished; the "
        "complete results are in {}\n",
        signal_name(signal), dir.string());
    return 128 + signal;
  }
  return 0;
}

/// Figures drawn into the staging folder before the swap. If they fail, the run's data files are
/// still moved into place (without figures) and the failure is reported after the run.
struct FigureStep {
  std::optional<std::string> error;
  bool write_failure = false;

  std::function<void(const std::filesystem::path&)> hook(const fs::Scenario& sc) {
    return [this, plots = sc.output.plots,
            replay = sc.output.replay](const std::filesystem::path& staging) {
      try {
        fleetform::plot::draw_run_folder(staging, staging, {plots, replay, {}});
      } catch (const std::exception& e) {
        error = e.what();
        write_failure = is_write_failure(e);
        std::error_code ec;
        std::filesystem::remove_all(staging / "plots", ec);
        std::filesystem::remove(staging / "replay.html", ec);
      }
    };
  }
};

int command_run(const RunArgs& args) {
  std::variant<fs::Scenario, int> loaded = run_scenario_of(args);
  if (const int* status = std::get_if<int>(&loaded)) return *status;
  const fs::Scenario& sc = std::get<fs::Scenario>(loaded);
  const std::optional<std::filesystem::path> folder = run_folder_of(args, sc);
  if (!folder) return kExitBadInput;
  const std::filesystem::path& dir = *folder;

  sim::RunOptions options;
  options.output_dir = dir;
  options.simulation.threads = args.threads;
  options.simulation.batched_plant = args.plant == "batched";
  fleetform::cli::ProgressBar progress(!args.quiet && isatty(2));
  options.observers.push_back(&progress);
  options.stop = &g_stop;
  FigureStep figures;
  if (!args.no_figures && (sc.output.plots || sc.output.replay) && sc.output.robots_csv) {
    options.before_commit = figures.hook(sc);
  }
  fleetform::cli::Ros2Run ros2;
  if (!ros2.prepare(args.ros2, sc, options)) return kExitBadInput;
  install_stop_handlers();
  sim::RunResult result;
  try {
    result = sim::run_scenario(sc, options);
  } catch (const fs::ScenarioError&) {
    throw;
  } catch (const std::exception& e) {
    progress.clear();
    return report_run_failure(e, dir);
  }
  if (figures.error) {
    std::cerr << "fleetform: cannot draw the figures: " << *figures.error
              << "; the run's data files "
              << "are in " << dir.string() << " without figures (`fleetform plot " << dir.string()
              << "` draws them again)\n";
    return figures.write_failure ? kExitWriteFailed : kExitError;
  }
  if (!args.quiet) print_summary(sc, result.metrics, dir);
  return run_exit_status(result, dir);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fleetform: neuro-adaptive formation control of nonholonomic mobile robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "fleetform " FLEETFORM_VERSION);  // project() VERSION

  RunArgs run_args;
  CLI::App* run =
      app.add_subcommand("run", "Run a scenario (file or built-in name; default paper-fig6)");
  run->add_option("scenario", run_args.scenario, "Scenario file or built-in name");
  run->add_option("-o,--output", run_args.output_dir, "Output folder (default out/<name>/)");
  run->add_option("--seed", run_args.seed, "Override the scenario's seed (0 to 2^64-1)");
  run->add_option("--duration", run_args.duration, "Override the scenario's duration (s)");
  run->add_flag("-q,--quiet", run_args.quiet, "No progress bar and no summary");
  run->add_flag("--no-figures", run_args.no_figures, "Skip plots/ and replay.html");
  run->add_option("--threads", run_args.threads, "Threads per tick (0, the default: every core)")
      ->check(CLI::Range(0, 65536));
  run->add_option("--plant", run_args.plant,
                  "Kernels: batched (default: plants and nn_velocity networks 8 robots at once) "
                  "or scalar (the per-robot reference); FLEETFORM_SIMD=scalar|sse2|avx2|avx512 "
                  "forces an instruction set")
      ->check(CLI::IsMember({"batched", "scalar"}));
  fleetform::cli::add_ros2_options(*run, run_args.ros2);
  fleetform::cli::add_set_option(*run, run_args.sets);

  fleetform::cli::SweepArgs sweep_args;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run a study: a scenario over parameter values and seeds, on every core");
  sweep->add_option("study", sweep_args.study, "Study file or built-in study name")->required();
  sweep->add_option("-o,--output", sweep_args.output_dir, "Output folder (default out/<name>/)");
  sweep->add_option("-j,--jobs", sweep_args.jobs, "Runs in parallel (default: every core)")
      ->check(CLI::Range(0, 4096));
  sweep->add_flag("--resume", sweep_args.resume, "Skip the runs an interrupted study finished");
  sweep->add_flag("-q,--quiet", sweep_args.quiet, "No progress and no summary");
  sweep->add_flag("--no-figures", sweep_args.no_figures, "Skip plots/");

  fleetform::cli::SlamArgs slam_args;
  CLI::App* slam = fleetform::cli::add_slam_command(app, slam_args);

  bool list_studies = false;
  CLI::App* list = app.add_subcommand("list", "List the built-in scenarios (or studies)");
  list->add_flag("--studies", list_studies, "List the built-in studies instead");
  std::string show_name;
  CLI::App* show = app.add_subcommand("show", "Print a built-in scenario or study as YAML");
  show->add_option("name", show_name, "Built-in scenario name")->required();
  std::string validate_file;
  CLI::App* validate = app.add_subcommand("validate", "Check a scenario file, print every problem");
  validate->add_option("file", validate_file, "Scenario file or built-in name")->required();
  std::vector<std::string> validate_sets;
  fleetform::cli::add_set_option(*validate, validate_sets);
  std::string plot_dir;
  CLI::App* plot = app.add_subcommand(
      "plot",
      "Redraw plots/ and replay.html of a run folder, or make videos of it (--video, --gif)");
  plot->add_option("dir", plot_dir, "Run folder")->required();
  fleetform::cli::VideoArgs video_args;
  fleetform::cli::add_video_options(*plot, video_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line error exits 2 with CLI11's message.
    const int status = app.exit(e);
    return status == 0 ? 0 : kExitBadInput;
  }

  if (*run || *sweep) {
    // FLEETFORM_SIMD (the kernels' instruction set) is checked before anything is simulated.
    try {
      fleetform::simd_level();
    } catch (const std::invalid_argument& e) {
      std::cerr << "fleetform: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  try {
    if (*list) return command_list(list_studies);
    if (*sweep) return fleetform::cli::command_sweep(sweep_args);
    if (*slam) return fleetform::cli::command_slam(slam_args);
    if (*show) return command_show(show_name);
    if (*validate) return command_validate(validate_file, validate_sets);
    if (*plot && fleetform::cli::video_options_without_video(video_args)) {
      std::cerr
          << "fleetform: plot: --fps, --speed, --video-size, --trail and --quiet need --video "
             "or --gif\n";
      return kExitBadInput;
    }
    if (*plot && video_args.wanted()) {
      install_stop_handlers();
      const int status = fleetform::cli::command_video(plot_dir, video_args, g_stop);
      if (status >= 0) return status;
      std::cerr << fmt::format("fleetform: interrupted by {}; no video written\n",
                               signal_name(g_signal));
      return 128 + (g_signal != 0 ? g_signal : SIGINT);
    }
    if (*plot) return command_plot(plot_dir);
    if (*run) return command_run(run_args);
  } catch (const fs::ScenarioError& e) {
    return print_diagnostics(e);
  } catch (const std::exception& e) {
    std::cerr << "fleetform: " << e.what() << "\n";
    return is_write_failure(e) ? kExitWriteFailed : kExitError;
  }
  return 0;
}
