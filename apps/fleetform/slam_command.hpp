#pragma once
// `fleetform slam LOG [-o DIR] [--association known|nearest|jcbb] [--estimate-noise] ...`:
// EKF-SLAM over a recorded CSV log or UTIAS MRCLAM folder (docs/slam.md).
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace fleetform::cli {

struct SlamArgs {
  std::string log;
  std::string output_dir;  // default out/slam-<log name>/
  std::string association = "jcbb";
  bool estimate_noise = false;
  int robot = 1;
  std::optional<double> half_track_m;
  std::optional<double> odometry_noise;
  std::optional<double> odometry_noise_floor;
  std::optional<double> odometry_correlation_s;
  std::optional<double> range_noise;
  std::optional<double> bearing_noise_deg;
  std::optional<double> gate_chi2;
  std::optional<double> new_landmark_chi2;
  std::optional<int> confirmations;
  std::optional<int> window_scans;
  std::optional<double> merge_chi2;
  std::optional<double> max_pose_inflation;
  std::optional<double> match_gate_m;
  std::string noise_file;
  std::string truth;             // CSV logs: landmark truth id,x,y
  std::string trajectory_truth;  // CSV logs: t,x,y,theta
  bool no_figures = false;
  bool quiet = false;
};

/// Adds the `slam` subcommand to `app`, filling `args`.
CLI::App* add_slam_command(CLI::App& app, SlamArgs& args);

/// Runs it; returns the exit status (0 ok, 2 a bad log, noise file or option).
int command_slam(const SlamArgs& args);

}  // namespace fleetform::cli
