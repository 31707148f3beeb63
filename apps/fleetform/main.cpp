// fleetform: the command-line program, one user of the library (docs/scenario.md, docs/outputs.md).
//   fleetform run [SCENARIO] [-o DIR] [--seed N] [--duration S] [--quiet] [--no-figures]
//   fleetform list | show NAME | validate FILE | plot DIR
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include "fleetform/common/types.hpp"
#include "fleetform/plot/plot.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/run.hpp"
#include "progress.hpp"

namespace fs = fleetform::scenario;
namespace sim = fleetform::sim;

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;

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
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  bool quiet = false;
  bool no_figures = false;
};

int command_list() {
  for (const fs::BuiltinScenario& b : fs::builtin_scenarios()) {
    std::cout << fmt::format("{:<16} {}\n", b.name, b.description);
  }
  return 0;
}

int command_show(const std::string& name) {
  const fs::BuiltinScenario* b = fs::find_builtin(name);
  if (!b) {
    std::cerr << "fleetform: no built-in scenario '" << name << "' (see `fleetform list`)\n";
    return kExitBadInput;
  }
  std::cout << b->yaml;
  return 0;
}

int command_validate(const std::string& file) {
  try {
    const fs::Scenario sc = fs::load_scenario(file);
    std::cout << file << ": ok (" << sc.name << ")\n";
    return 0;
  } catch (const fs::ScenarioError& e) {
    return print_diagnostics(e);
  }
}

int command_plot(const std::string& dir) {
  const fleetform::plot::RunData run = fleetform::plot::load_run(dir);
  fleetform::plot::render_figures(run);
  fleetform::plot::write_replay(run);
  std::cout << "wrote " << (std::filesystem::path(dir) / "plots").string() << " and replay.html\n";
  return 0;
}

int command_run(const RunArgs& args) {
  fs::Scenario sc;
  try {
    sc = fs::load_scenario(args.scenario);
  } catch (const fs::ScenarioError& e) {
    return print_diagnostics(e);
  }
  if (args.seed) sc.seed = *args.seed;
  if (args.duration) {
    if (!(std::isfinite(*args.duration) && *args.duration > 0.0)) {
      std::cerr << "fleetform: --duration must be > 0 s\n";
      return kExitBadInput;
    }
    sc.duration = *args.duration;
  }
  sim::RunOptions options;
  options.output_dir = args.output_dir.empty() ? std::filesystem::path("out") / sc.name
                                               : std::filesystem::path(args.output_dir);
  fleetform::cli::ProgressBar progress(!args.quiet && isatty(2));
  options.observers.push_back(&progress);
  const sim::RunResult result = sim::run_scenario(sc, options);
  if (!args.no_figures && (sc.output.plots || sc.output.replay) && sc.output.robots_csv) {
    const fleetform::plot::RunData run = fleetform::plot::load_run(options.output_dir);
    if (sc.output.plots) fleetform::plot::render_figures(run);
    if (sc.output.replay) fleetform::plot::write_replay(run);
  }
  if (!args.quiet) print_summary(sc, result.metrics, options.output_dir);
  if (result.diverged()) {
    std::cerr << "fleetform: " << result.message << " (results up to then are in "
              << options.output_dir.string() << ")\n";
    return kExitDiverged;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fleetform: neuro-adaptive formation control of nonholonomic mobile robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "fleetform 0.1.0");

  RunArgs run_args;
  CLI::App* run =
      app.add_subcommand("run", "Run a scenario (file or built-in name; default paper-fig6)");
  run->add_option("scenario", run_args.scenario, "Scenario file or built-in name");
  run->add_option("-o,--output", run_args.output_dir, "Output folder (default out/<name>/)");
  run->add_option("--seed", run_args.seed, "Override the scenario's seed");
  run->add_option("--duration", run_args.duration, "Override the scenario's duration (s)");
  run->add_flag("-q,--quiet", run_args.quiet, "No progress bar and no summary");
  run->add_flag("--no-figures", run_args.no_figures, "Skip plots/ and replay.html");

  CLI::App* list = app.add_subcommand("list", "List the built-in scenarios");
  std::string show_name;
  CLI::App* show = app.add_subcommand("show", "Print a built-in scenario as YAML");
  show->add_option("name", show_name, "Built-in scenario name")->required();
  std::string validate_file;
  CLI::App* validate = app.add_subcommand("validate", "Check a scenario file, print every problem");
  validate->add_option("file", validate_file, "Scenario file or built-in name")->required();
  std::string plot_dir;
  CLI::App* plot = app.add_subcommand("plot", "Redraw plots/ and replay.html of a run folder");
  plot->add_option("dir", plot_dir, "Run folder")->required();

  CLI11_PARSE(app, argc, argv);

  try {
    if (*list) return command_list();
    if (*show) return command_show(show_name);
    if (*validate) return command_validate(validate_file);
    if (*plot) return command_plot(plot_dir);
    if (*run) return command_run(run_args);
  } catch (const fs::ScenarioError& e) {
    return print_diagnostics(e);
  } catch (const std::exception& e) {
    std::cerr << "fleetform: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
