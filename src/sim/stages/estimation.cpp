// The estimation stage: the SLAM leader's EKF predicts with the odometry of the period and fuses a
// landmark scan when one is due (docs/design.md §5). Every other robot knows its own pose: the
// sensing stage copies it.
#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/sensors.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim {

void scan_landmarks(const Model& m, Data& d) {
  SlamRuntime& slam = d.slam;
  const model::RobotState& s = d.robots[m.slam_leader.index()].state;
  slam::sense_landmarks(Vec3(s.x, s.y, s.theta), m.landmarks, m.scenario.leader->slam.sensor,
                        slam.rng, slam.observations);
  for (const slam::LandmarkObservation& o : slam.observations) {
    if (o.true_id >= 0 && !slam.observed[o.true_id]) {
      slam.observed[o.true_id] = 1;
      ++slam.observed_count;
    }
  }
  slam.filter->update(slam.observations);
}

namespace stages {

bool estimation(const Model& m, Data& d, const StageContext&) {
  if (!m.slam_leader.valid()) return true;
  const double dt = m.scenario.dt.control;
  const long long next_tick = d.tick + 1;
  SlamRuntime& slam = d.slam;
  slam.filter->predict(slam.last_odometry, dt);
  // During a sensor outage the filter only predicts: its covariance grows until the landmarks
  // are seen again.
  if (next_tick % m.ticks_per_scan == 0 &&
      !m.scenario.leader->slam.sensor.in_outage(next_tick * dt)) {
    scan_landmarks(m, d);
  }
  const Vec3 pose = slam.filter->pose();
  d.robots[m.slam_leader.index()].estimate = model::RobotState{
      pose.x(), pose.y(), pose.z(), slam.last_odometry.v, slam.last_odometry.omega};
  return true;
}

bool advance_clock(const Model&, Data& d, const StageContext&) {
  ++d.tick;
  return true;
}

}  // namespace stages
}  // namespace fleetform::sim
