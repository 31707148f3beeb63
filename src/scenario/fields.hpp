#pragma once
// The one field list per configuration struct: it names every YAML key once and drives both
// reading (YamlReader) and writing of the resolved scenario (YamlWriter).
#include "fleetform/scenario/scenario.hpp"

namespace fleetform::model {
template <class A>
void fields(A& a, FrictionParams& f) {
  a("viscous", f.viscous);
  a("coulomb", f.coulomb);
  a("coulomb_smoothing", f.coulomb_smoothing);
}
template <class A>
void fields(A& a, DisturbanceParams& d) {
  a("amplitude", d.amplitude);
  a("frequency", d.frequency);
}
template <class A>
void fields(A& a, PayloadParams& p) {
  a("time", p.time);
  a("mass", p.mass);
  a("inertia", p.inertia);
}
template <class A>
void fields(A& a, RobotParams& p) {
  a("mass", p.mass);
  a("inertia", p.inertia);
  a("wheel_radius", p.wheel_radius);
  a("half_track", p.half_track);
  a("lookahead", p.lookahead);
  a("com_offset", p.com_offset);
  a("body_radius", p.body_radius);
  a("max_wheel_torque", p.max_wheel_torque);
  a("friction", p.friction);
  a("disturbance", p.disturbance);
  a("payload", p.payload);
}
}  // namespace fleetform::model

namespace fleetform::control {
template <class A>
void fields(A& a, KinematicLawConfig& k) {
  a("type", k.type);
  a("kp", k.kp);
  a("k1", k.k1);
  a("k2", k.k2);
  a("k3", k.k3);
}
template <class A>
void fields(A& a, NeuralNetConfig& n) {
  a("hidden", n.hidden);
  a("f_gain", n.f_gain);
  a("g_gain", n.g_gain);
  a("kappa", n.kappa);
  a("kz", n.kz);
  a("zb", n.zb);
  a("initial_v_range", n.initial_v_range);
}
}  // namespace fleetform::control

namespace fleetform::reference {
template <class A>
void fields(A& a, PathConfig& p) {
  a("type", p.type);
  a("waypoints", p.waypoints);
  a("speed", p.speed);
  a("loop", p.loop);
  a("corner_radius", p.corner_radius);
  a("center", p.center);
  a("radius", p.radius);
  a("start_time", p.start_time);
  a("phase", p.phase);
  a("clockwise", p.clockwise);
}
}  // namespace fleetform::reference

namespace fleetform::slam {
template <class A>
void fields(A& a, RangeBearingSensorConfig& s) {
  a("range", s.range);
  a("fov_deg", s.fov_deg);
  a("range_noise", s.range_noise);
  a("bearing_noise_deg", s.bearing_noise_deg);
  a("rate", s.rate);
  a("outages", s.outages);
}
template <class A>
void fields(A& a, JcbbConfig& j) {
  a("joint_confidence", j.joint_confidence);
  a("confirmations", j.confirmations);
  a("window_scans", j.window_scans);
  a("max_tentative", j.max_tentative);
  a("max_nodes", j.max_nodes);
  a("merge_chi2", j.merge_chi2);
  a("max_pose_inflation", j.max_pose_inflation);
}
template <class A>
void fields(A& a, SlamConfig& s) {
  a("enabled", s.enabled);
  a("association", s.association);
  a("sensor", s.sensor);
  a("jcbb", s.jcbb);
  a("odometry_noise", s.odometry_noise);
  a("odometry_noise_floor", s.odometry_noise_floor);
  a("odometry_correlation_s", s.odometry_correlation_s);
  a("gate_chi2", s.gate_chi2);
  a("new_landmark_chi2", s.new_landmark_chi2);
  a("initial_position_std", s.initial_position_std);
  a("initial_heading_std_deg", s.initial_heading_std_deg);
  a("max_landmarks", s.max_landmarks);
}
}  // namespace fleetform::slam

namespace fleetform::scenario {
template <class A>
void fields(A& a, NavigationConfig& n) {
  a("goals", n.goals);
  a("goal_tolerance", n.goal_tolerance);
  a("map", n.map);
  a("grid_resolution", n.grid_resolution);
  a("planner", n.planner);
  a("clearance", n.clearance);
  a("local", n.local);
  a("replan_period", n.replan_period);
  a("max_speed", n.max_speed);
}
}  // namespace fleetform::scenario

namespace fleetform::formation {
template <class A>
void fields(A& a, CommunicationConfig& c) {
  a("latency", c.latency);
  a("rate", c.rate);
  a("loss", c.loss);
  a("timeout", c.timeout);
  a("seed_offset", c.seed_offset);
}
template <class A>
void fields(A& a, AdaptConfig& c) {
  a("mode", c.mode);
  a("min_radius", c.min_radius);
  a("margin", c.margin);
  a("regrow_rate", c.regrow_rate);
  a("ahead", c.ahead);
  a("behind", c.behind);
  a("column_spacing", c.column_spacing);
  a("column_hold", c.column_hold);
}
template <class A>
void fields(A& a, FormationConfig& f) {
  a("spacing", f.spacing);
  a("sensing_range", f.sensing_range);
  a("attraction_gain", f.attraction_gain);
  a("repulsion_gain", f.repulsion_gain);
  a("leader_safety_fraction", f.leader_safety_fraction);
  a("leader_repulsion_gain", f.leader_repulsion_gain);
  a("obstacle_safety_distance", f.obstacle_safety_distance);
  a("obstacle_repulsion_gain", f.obstacle_repulsion_gain);
  a("max_speed", f.max_speed);
  a("reference_mode", f.reference_mode);
  a("sensing_noise", f.sensing_noise);
  a("body_margin", f.body_margin);
  a("body_repulsion_gain", f.body_repulsion_gain);
  a("fixed_orientation", f.fixed_orientation);
  a("orientation", f.orientation);
  a("adapt", f.adapt);
}
}  // namespace fleetform::formation

namespace fleetform::world {
template <class A>
void fields(A& a, LidarConfig& l) {
  a("beams", l.beams);
  a("fov_deg", l.fov_deg);
  a("range", l.range_m);
  a("range_noise", l.range_noise_m);
  a("rate", l.rate_hz);
}
}  // namespace fleetform::world

namespace fleetform::scenario {
template <class A>
void fields(A& a, TimeSteps& t) {
  a("physics", t.physics);
  a("control", t.control);
  a("log", t.log);
}
template <class A>
void fields(A& a, Obstacle& o) {
  a("center", o.center);
  a("radius", o.radius_m);
}
template <class A>
void fields(A& a, LandmarkField& f) {
  a("count", f.count);
  a("min_corner", f.min_corner);
  a("max_corner", f.max_corner);
  a("min_separation", f.min_separation);
}
template <class A>
void fields(A& a, Fault& f) {
  a("robot", f.robot);
  a("at", f.at);
  a("kind", f.kind);
  a("successor", f.successor);
}
template <class A>
void fields(A& a, Squads& s) {
  a("count", s.count);
  a("columns", s.columns);
  a("offset", s.offset);
}
template <class A>
void fields(A& a, OutputOptions& o) {
  a("plots", o.plots);
  a("replay", o.replay);
  a("robots_csv", o.robots_csv);
  a("robots_every", o.robots_every);
  a("nn_every", o.nn_every);
  a("scans_every", o.scans_every);  // optional: written only when given
  a("map_every", o.map_every_s);  // optional likewise (1 s when not given)
}
}  // namespace fleetform::scenario
