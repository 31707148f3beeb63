#include "slam_command.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "fleetform/plot/slam_log_figures.hpp"
#include "fleetform/scenario/yaml_load.hpp"
#include "fleetform/slam/log_outputs.hpp"

namespace fleetform::cli {
namespace {
namespace fs = std::filesystem;

constexpr int kExitBadInput = 2;
/// A noise file holds four numbers; anything far larger is not one (and is not read whole).
constexpr std::uintmax_t kMaxNoiseFileBytes = 1 << 20;

/// A bad noise file or option: "file:line:column: key: message" or "option: message".
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The text of the --noise file, refused (naming --noise) when it is not a readable regular file
/// of at most kMaxNoiseFileBytes.
std::string noise_file_text(const std::string& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw BadInput(fmt::format("--noise: {}: is a directory", file));
  if (!fs::exists(file, ec)) throw BadInput(fmt::format("--noise: {}: no such file", file));
  if (!fs::is_regular_file(file, ec)) {
    throw BadInput(fmt::format("--noise: {}: not a regular file", file));
  }
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec || size > kMaxNoiseFileBytes) {
    throw BadInput(fmt::format("--noise: {}: larger than {} bytes", file, kMaxNoiseFileBytes));
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in || in.bad()) throw BadInput(fmt::format("--noise: {}: cannot read the file", file));
  return text.str();
}

/// Reads a noise file (YAML mapping with the keys of metrics.json's slam.noise) into `config`.
void read_noise_file(const std::string& file, slam::SlamConfig& config) {
  YAML::Node root;
  try {
    // The bounded loader: a deeply nested or alias-bomb file is refused at its line and column.
    const std::vector<YAML::Node> documents = scenario::load_all(noise_file_text(file));
    if (!documents.empty()) root = documents.front();
  } catch (const YAML::Exception& e) {
    throw BadInput(fmt::format("{}:{}:{}: {}", file, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!root.IsMap()) throw BadInput(fmt::format("{}:1:1: must be a mapping of noise keys", file));
  for (const auto& kv : root) {
    if (!kv.first.IsScalar()) {
      const YAML::Mark km = kv.first.Mark();
      throw BadInput(
          fmt::format("{}:{}:{}: keys must be noise key names", file, km.line + 1, km.column + 1));
    }
    const std::string key = kv.first.as<std::string>();
    const YAML::Mark mark = kv.second.Mark();
    double value = 0.0;
    try {
      value = kv.second.as<double>();
    } catch (const YAML::Exception&) {
      throw BadInput(
          fmt::format("{}:{}:{}: {}: must be a number", file, mark.line + 1, mark.column + 1, key));
    }
    if (key == "odometry_noise") {
      config.odometry_noise = value;
    } else if (key == "odometry_noise_floor") {
      config.odometry_noise_floor = value;
    } else if (key == "odometry_correlation_s") {
      config.odometry_correlation_s = value;
    } else if (key == "range_noise") {
      config.sensor.range_noise = value;
    } else if (key == "bearing_noise_deg") {
      config.sensor.bearing_noise_deg = value;
    } else {
      const YAML::Mark km = kv.first.Mark();
      throw BadInput(
          fmt::format("{}:{}:{}: {}: unknown key (odometry_noise, odometry_noise_floor, "
                      "odometry_correlation_s, range_noise, bearing_noise_deg)",
                      file, km.line + 1, km.column + 1, key));
    }
  }
}

void write_noise_file(const fs::path& file, const slam::SlamConfig& c) {
  std::ofstream out(file);
  out << fmt::format(
      "# noise used by fleetform slam (reuse with --noise {})\nodometry_noise: {}\n"
      "odometry_noise_floor: {}\nodometry_correlation_s: {}\nrange_noise: {}\n"
      "bearing_noise_deg: {}\n",
      file.filename().string(), c.odometry_noise, c.odometry_noise_floor, c.odometry_correlation_s,
      c.sensor.range_noise, c.sensor.bearing_noise_deg);
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

slam::LogRunOptions options_from(const SlamArgs& args) {
  slam::LogRunOptions o;
  if (!parse_enum(args.association, o.slam.association)) {
    throw BadInput(fmt::format("--association: must be {}", enum_choices<slam::DataAssociation>()));
  }
  if (!args.noise_file.empty()) read_noise_file(args.noise_file, o.slam);
  if (args.half_track_m) o.half_track_m = *args.half_track_m;
  if (args.odometry_noise) o.slam.odometry_noise = *args.odometry_noise;
  if (args.odometry_noise_floor) o.slam.odometry_noise_floor = *args.odometry_noise_floor;
  if (args.odometry_correlation_s) o.slam.odometry_correlation_s = *args.odometry_correlation_s;
  if (args.range_noise) o.slam.sensor.range_noise = *args.range_noise;
  if (args.bearing_noise_deg) o.slam.sensor.bearing_noise_deg = *args.bearing_noise_deg;
  if (args.gate_chi2) o.slam.gate_chi2 = *args.gate_chi2;
  if (args.new_landmark_chi2) o.slam.new_landmark_chi2 = *args.new_landmark_chi2;
  if (args.confirmations) o.slam.jcbb.confirmations = *args.confirmations;
  if (args.window_scans) o.slam.jcbb.window_scans = *args.window_scans;
  if (args.match_gate_m) o.match_gate_m = *args.match_gate_m;
  if (args.merge_chi2) o.slam.jcbb.merge_chi2 = *args.merge_chi2;
  if (args.max_pose_inflation) o.slam.jcbb.max_pose_inflation = *args.max_pose_inflation;
  ConfigErrors errors;
  o.validate(errors);
  if (!errors.empty()) {
    std::string text;
    for (const ConfigError& e : errors) text += fmt::format("{}: {}\n", e.key, e.message);
    text.pop_back();
    throw BadInput(text);
  }
  return o;
}

}  // namespace

CLI::App* add_slam_command(CLI::App& app, SlamArgs& a) {
  CLI::App* c = app.add_subcommand(
      "slam", "EKF-SLAM over a recorded log (CSV log or UTIAS MRCLAM folder, docs/slam.md)");
  c->add_option("log", a.log, "CSV log file or MRCLAM dataset folder")->required();
  c->add_option("-o,--output", a.output_dir, "Output folder (default out/slam-<log name>/)");
  c->add_option("--association", a.association, "known, nearest or jcbb (default)")
      ->check(CLI::IsMember({"known", "nearest", "jcbb"}));
  c->add_flag("--estimate-noise", a.estimate_noise,
              "Fit the odometry and sensor noise from the innovations first");
  c->add_option("--robot", a.robot, "MRCLAM: the robot (1..5, default 1)")->check(CLI::Range(1, 5));
  c->add_option("--half-track", a.half_track_m, "Half the wheel track R (m, default 0.13)");
  c->add_option("--odometry-noise", a.odometry_noise, "Relative std of each wheel's speed");
  c->add_option("--odometry-noise-floor", a.odometry_noise_floor, "Wheel speed std floor (m/s)");
  c->add_option("--odometry-correlation", a.odometry_correlation_s,
                "Time-correlated odometry error (s; 0 = white, the default)");
  c->add_option("--range-noise", a.range_noise, "Range std (m)");
  c->add_option("--bearing-noise-deg", a.bearing_noise_deg, "Bearing std (deg)");
  c->add_option("--gate-chi2", a.gate_chi2, "Association gate on d^2 (default 9.21)");
  c->add_option("--new-landmark-chi2", a.new_landmark_chi2,
                "d^2 to every entry above which a detection is new (default 25)");
  c->add_option("--confirmations", a.confirmations, "jcbb: sightings that confirm a landmark (3)");
  c->add_option("--window-scans", a.window_scans, "jcbb: scans a tentative landmark waits (20)");
  c->add_option("--merge-chi2", a.merge_chi2,
                "jcbb: merge jointly compatible entries below this d^2 (9.21; 0 = off)");
  c->add_option("--max-pose-inflation", a.max_pose_inflation,
                "jcbb: largest pose covariance scale tried to explain a scan (4; 1 = off)");
  c->add_option("--match-gate", a.match_gate_m,
                "Geometric evaluation: match distance (m, default 0.3)");
  c->add_option("--noise", a.noise_file, "YAML file of the noise keys (e.g. DIR/noise.yaml)");
  c->add_option("--truth", a.truth, "CSV logs: landmark truth id,x,y");
  c->add_option("--trajectory-truth", a.trajectory_truth, "CSV logs: trajectory truth t,x,y,theta");
  c->add_flag("--no-figures", a.no_figures, "Skip plots/");
  c->add_flag("-q,--quiet", a.quiet, "No summary");
  return c;
}

int command_slam(const SlamArgs& args) {
  slam::SlamLog log;
  slam::LogRunOptions options;
  try {
    options = options_from(args);
    std::error_code ec;
    // Any folder is read as MRCLAM, so that one without the dataset files is told which are
    // missing.
    if (fs::is_directory(args.log, ec)) {
      if (!args.truth.empty() || !args.trajectory_truth.empty()) {
        throw BadInput("--truth/--trajectory-truth: an MRCLAM folder brings its own truth");
      }
      log = slam::read_mrclam(args.log, args.robot);
    } else {
      std::optional<fs::path> truth, trajectory;
      if (!args.truth.empty()) truth = args.truth;
      if (!args.trajectory_truth.empty()) trajectory = args.trajectory_truth;
      log = slam::read_csv_log(args.log, truth, trajectory);
    }
  } catch (const slam::LogError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const BadInput& e) {
    std::cerr << "fleetform slam: " << e.what() << "\n";
    return kExitBadInput;
  }
  int noise_passes = 0;
  if (args.estimate_noise) {
    const slam::NoiseEstimate estimate = slam::estimate_noise(log, options);
    options.slam = estimate.config;
    noise_passes = estimate.iterations;
  }
  const slam::LogRunResult result = slam::run_slam_log(log, options);
  fs::path dir = args.output_dir;
  if (dir.empty()) {
    const fs::path source = fs::path(args.log);
    const std::string name = source.filename().empty() ? source.parent_path().filename().string()
                                                       : source.stem().string();
    dir = fs::path("out") / ("slam-" + name);
  }
  slam::write_log_outputs(dir, log, result);
  write_noise_file(dir / "noise.yaml", result.config);
  if (!args.no_figures) plot::render_slam_log_figures(dir, log, result);
  if (!args.quiet) {
    const slam::LogMetrics& m = result.metrics;
    std::cout << fmt::format(
        "fleetform slam: {} ({}): {} scans, {} map entries for {} landmarks{}{}{}{}; wrote {}\n",
        log.source, to_string(result.config.association), m.scans, m.map_entries, m.true_landmarks,
        m.extra_entries >= 0 ? fmt::format(", {} extra", m.extra_entries) : "",
        m.map_rmse_m >= 0 ? fmt::format(", map RMSE {:.3f} m", m.map_rmse_m) : "",
        m.geometric.evaluated ? fmt::format(" (geometric: {} extra, RMSE {:.3f} m)",
                                            m.geometric.extra_entries, m.geometric.map_rmse_m)
                              : "",
        noise_passes > 0 ? fmt::format(", noise fitted in {} passes", noise_passes) : "",
        dir.string());
  }
  return 0;
}

}  // namespace fleetform::cli
