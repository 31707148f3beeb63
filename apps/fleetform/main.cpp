// fleetform: command-line program (DESIGN.md section 6).
//   fleetform run [SCENARIO] [-o DIR] [--seed N] [--duration S] [--quiet] [--no-figures]
//   fleetform list | show NAME | validate FILE | plot DIR
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "fleetform/plot/plot.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fs = fleetform::scenario;

namespace {

std::string format_metric(const nlohmann::ordered_json& j, const char* key, double scale = 1.0,
                          const char* unit = "") {
  if (!j.contains(key) || j[key].is_null()) return "n/a";
  return fmt::format("{:.4g}{}", j[key].get<double>() * scale, unit);
}

void print_summary(const fs::Scenario& sc, const fleetform::sim::RunResult& result,
                   const std::filesystem::path& dir) {
  const auto& m = result.metrics;
  std::cout << fmt::format("fleetform: {} (seed {}) simulated {:.1f} s in {:.2f} s wall time\n",
                           sc.name, sc.seed, m["sim_time_s"].get<double>(),
                           m["wall_time_s"].get<double>());
  if (!m["formation"].is_null()) {
    const auto& f = m["formation"];
    std::cout << fmt::format(
        "  formation: {} followers, radius {:.3f} m; time to formation {}; radius error rms {}, "
        "final max {}; spacing error final max {}; min distance {}; collisions {}\n",
        f["followers"].get<int>(), f["target_radius_m"].get<double>(),
        format_metric(f, "time_to_formation_s", 1.0, " s"),
        format_metric(f, "radius_error_rms_m", 100.0, " cm"),
        format_metric(f, "radius_error_final_max_m", 100.0, " cm"),
        format_metric(f, "spacing_error_final_max_m", 100.0, " cm"),
        format_metric(f, "min_robot_distance_m", 1.0, " m"), f["collisions"].get<int>());
  }
  std::cout << fmt::format("  tracking: rms {}, second half rms {}, final max {}\n",
                           format_metric(m["tracking"], "rms_m", 100.0, " cm"),
                           format_metric(m["tracking"], "rms_second_half_m", 100.0, " cm"),
                           format_metric(m["tracking"], "final_max_m", 100.0, " cm"));
  if (!m["slam"].is_null()) {
    const auto& s = m["slam"];
    std::cout << fmt::format(
        "  slam: pose rmse {}, heading rmse {}, mean NEES {}, landmarks mapped {}/{}\n",
        format_metric(s, "pose_rmse_m", 100.0, " cm"),
        format_metric(s, "heading_rmse_rad", 180.0 / 3.14159265358979, " deg"),
        format_metric(s, "nees_mean"), s["landmarks_mapped"].get<int>(),
        s["landmarks_true"].get<int>());
  }
  std::cout << fmt::format("  control: torque rms {}, saturation {}\n",
                           format_metric(m["control"], "torque_rms_nm", 1.0, " N m"),
                           format_metric(m["control"], "saturation_fraction", 100.0, " %"));
  std::cout << "  wrote " << dir.string() << "\n";
}

int print_diagnostics(const fs::ScenarioError& e) {
  for (const fs::Diagnostic& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
  std::cerr << fmt::format("fleetform: {} problem{} in the scenario\n", e.diagnostics().size(),
                           e.diagnostics().size() == 1 ? "" : "s");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fleetform: neuro-adaptive formation control of nonholonomic mobile robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "fleetform 0.1.0");

  std::string scenario_arg = fs::kDefaultScenario;
  std::string output_dir;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  bool quiet = false, no_figures = false;
  CLI::App* run =
      app.add_subcommand("run", "Run a scenario (file or built-in name; default paper-fig6)");
  run->add_option("scenario", scenario_arg, "Scenario file or built-in name");
  run->add_option("-o,--output", output_dir, "Output folder (default out/<name>/)");
  run->add_option("--seed", seed, "Override the scenario's seed");
  run->add_option("--duration", duration, "Override the scenario's duration (s)");
  run->add_flag("-q,--quiet", quiet, "No progress bar and no summary");
  run->add_flag("--no-figures", no_figures, "Skip plots/ and replay.html");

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
    if (*list) {
      for (const fs::BuiltinScenario& b : fs::builtin_scenarios()) {
        std::cout << fmt::format("{:<16} {}\n", b.name, b.description);
      }
      return 0;
    }
    if (*show) {
      const fs::BuiltinScenario* b = fs::find_builtin(show_name);
      if (!b) {
        std::cerr << "fleetform: no built-in scenario '" << show_name
                  << "' (see `fleetform list`)\n";
        return 2;
      }
      std::cout << b->yaml;
      return 0;
    }
    if (*validate) {
      try {
        const fs::Scenario sc = fs::load_scenario(validate_file);
        std::cout << validate_file << ": ok (" << sc.name << ")\n";
        return 0;
      } catch (const fs::ScenarioError& e) {
        return print_diagnostics(e);
      }
    }
    if (*plot) {
      const fleetform::plot::RunData run = fleetform::plot::load_run(plot_dir);
      fleetform::plot::render_figures(run);
      fleetform::plot::write_replay(run);
      std::cout << "wrote " << (std::filesystem::path(plot_dir) / "plots").string()
                << " and replay.html\n";
      return 0;
    }
    if (*run) {
      fs::Scenario sc;
      try {
        sc = fs::load_scenario(scenario_arg);
      } catch (const fs::ScenarioError& e) {
        return print_diagnostics(e);
      }
      if (seed) sc.seed = *seed;
      if (duration) {
        if (!(std::isfinite(*duration) && *duration > 0.0)) {
          std::cerr << "fleetform: --duration must be > 0 s\n";
          return 2;
        }
        sc.duration = *duration;
      }
      fleetform::sim::RunOptions options;
      options.output_dir = output_dir.empty() ? std::filesystem::path("out") / sc.name
                                              : std::filesystem::path(output_dir);
      options.quiet = quiet;
      options.figures = !no_figures;
      const fleetform::sim::RunResult result = fleetform::sim::run_scenario(sc, options);
      if (!quiet) print_summary(sc, result, options.output_dir);
      if (result.diverged) {
        std::cerr << "fleetform: " << result.message << " (results up to then are in "
                  << options.output_dir.string() << ")\n";
        return 3;
      }
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "fleetform: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
