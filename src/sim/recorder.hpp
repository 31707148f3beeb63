#pragma once
// The "record" stage: CSV rows at every log tick and the running sums behind metrics.json.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "fleet.hpp"
#include "fleetform/formation/metrics.hpp"
#include "fleetform/io/csv_writer.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/slam/ekf_slam.hpp"

namespace fleetform::sim {

/// The leader's SLAM state as the recorder sees it.
struct SlamView {
  const slam::EkfSlam* filter = nullptr;
  const RobotRuntime* leader = nullptr;
  std::span<const Vec2> landmarks;  // true
  int observed_landmarks = 0;       // true landmarks seen at least once by the sensor
};

class Recorder {
 public:
  Recorder(const scenario::Scenario& scenario, const Fleet& fleet, const std::filesystem::path& dir,
           bool with_slam);

  /// One log tick: robots.csv, nn.csv, formation.csv, slam.csv rows and the metric sums.
  void log(double t_s, const Fleet& fleet, const std::optional<SlamView>& slam);
  /// Every control tick: torque statistics.
  void control_tick(const Fleet& fleet);
  /// Writes landmarks.csv and assembles the metrics (without wall time).
  nlohmann::ordered_json finish(double t_end_s, const Fleet& fleet,
                                const std::optional<SlamView>& slam);
  void flush();

 private:
  const scenario::Scenario& scenario_;
  std::filesystem::path dir_;
  std::unique_ptr<io::CsvWriter> robots_csv_, nn_csv_, formation_csv_, slam_csv_;
  // formation
  std::vector<formation::FormationTracker> trackers_;
  std::unique_ptr<formation::ContactMonitor> contacts_;
  std::vector<Vec2> scratch_points_, axles_;
  std::vector<double> body_radii_;
  // tracking: robots whose desired point is a genuine reference (not p_d = P)
  double track_sum_sq_ = 0.0, track_sum_sq_late_ = 0.0;
  long long track_count_ = 0, track_count_late_ = 0;
  double track_final_max_ = 0.0;
  // control
  double torque_sum_sq_ = 0.0;
  long long torque_count_ = 0, saturated_count_ = 0;
  // slam
  double pose_sum_sq_ = 0.0, heading_sum_sq_ = 0.0, nees_sum_ = 0.0;
  long long slam_count_ = 0;
};

}  // namespace fleetform::sim
