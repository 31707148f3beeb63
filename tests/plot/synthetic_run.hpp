#pragma once
// Writes a synthetic run folder following docs/outputs.md, for the plot and replay tests.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fleetform/common/types.hpp"

namespace fleetform::plot::test {

struct SyntheticRun {
  int followers = 3;
  int groups = 1;   // each group: one leader + `followers` followers
  int ticks = 201;  // log ticks
  double dt = 0.05;
  bool virtual_leader = false;
  bool formation = true, nn = true, slam = true, landmarks = true;
  double rho = 1.2;  // target radius
  double lookahead = 0.8;
  double body_radius = 0.55;
  int n_landmarks = 6;
};

inline double leader_x(double t, int g) {
  return 2.0 + 0.3 * t + 8.0 * g;
}
inline double leader_y(double t, int g) {
  return 1.0 + 1.5 * std::sin(0.1 * t) + 3.0 * g;
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// Writes the folder and returns its robot count.
inline int write_synthetic_run(const std::filesystem::path& dir, const SyntheticRun& c) {
  namespace fs = std::filesystem;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int per_group = c.followers + 1;
  const int n = per_group * c.groups;
  std::string fleet = "robot,name,role,group,body_radius_m,lookahead_m,controller\n";
  for (int i = 0; i < n; ++i) {
    const int g = i / per_group;
    const bool leader = i % per_group == 0;
    const char* role = leader ? (c.virtual_leader ? "virtual_leader" : "leader") : "follower";
    fleet += fmt::format("{},{},{},{},{},{},{}\n", i,
                         leader ? fmt::format("leader{}", g) : fmt::format("f{}", i), role, g,
                         (leader && c.virtual_leader) ? 0.0 : c.body_radius,
                         (leader && c.virtual_leader) ? 0.0 : c.lookahead, "nn_velocity");
  }
  write_file(dir / "fleet.csv", fleet);

  std::string robots = "t,robot,role,x,y,theta,v,omega,px,py,pdx,pdy,tau_r,tau_l\n";
  std::string nn = "t,robot,w_norm,v_norm\n";
  std::string form =
      "t,radius_error_rms_m,radius_error_max_m,spacing_error_max_m,min_robot_distance_m,in_"
      "formation\n";
  std::string slam =
      "t,x,y,theta,x_est,y_est,theta_est,cov_xx,cov_xy,cov_xtheta,cov_yy,cov_ytheta,cov_thetatheta,"
      "nees,landmarks_mapped\n";
  robots.reserve(static_cast<std::size_t>(c.ticks) * n * 90);
  for (int k = 0; k < c.ticks; ++k) {
    const double t = k * c.dt;
    const double conv = std::exp(-0.3 * t);  // followers converge onto the polygon
    for (int i = 0; i < n; ++i) {
      const int g = i / per_group, j = i % per_group;
      const double lx = leader_x(t, g), ly = leader_y(t, g);
      const double lth = std::atan2(0.15 * std::cos(0.1 * t), 0.3);
      double x, y, th;
      double d = c.lookahead;
      if (j == 0) {
        x = lx;
        y = ly;
        th = lth;
        if (c.virtual_leader) d = 0.0;
      } else {
        const double a = 2.0 * kPi * (j - 1) / c.followers;
        const double r = c.rho * (1.0 + 1.5 * conv);
        const double lpx = lx + c.lookahead * std::cos(lth), lpy = ly + c.lookahead * std::sin(lth);
        // control point on the ring around the leader's control point; axle d behind it
        const double px = lpx + r * std::cos(a + 0.5 * conv),
                     py = lpy + r * std::sin(a + 0.5 * conv);
        th = lth;
        x = px - d * std::cos(th);
        y = py - d * std::sin(th);
      }
      const double px = x + d * std::cos(th), py = y + d * std::sin(th);
      const double err = 0.2 * conv * (1 + 0.1 * i);
      const bool virt = j == 0 && c.virtual_leader;
      robots += fmt::format(
          "{:.9g},{},{},{:.9g},{:.9g},{:.9g},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", t,
          i, j == 0 ? (c.virtual_leader ? "virtual_leader" : "leader") : "follower", x, y, th,
          virt ? 0.0 : 0.3, 0.0, px, py, px + err, py, virt ? 0.0 : 5.0 * std::sin(t + i),
          virt ? 0.0 : 4.0 * std::cos(t + i));
      if (c.nn && !virt)
        nn += fmt::format("{:.9g},{},{:.9g},{:.9g}\n", t, i, 1.0 - conv + 0.01 * i,
                          0.5 + 0.1 * (1.0 - conv));
    }
    form +=
        fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", t, 1.5 * c.rho * conv * 0.7,
                    1.5 * c.rho * conv + 1e-4, 2.0 * c.rho * conv + 2e-4, 1.5, conv < 0.02 ? 1 : 0);
    const double sx = leader_x(t, 0), sy = leader_y(t, 0);
    slam += fmt::format(
        "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{},{},{},{},{:.9g},{}\n", t, sx, sy,
        0.1, sx + 0.02 * std::sin(t), sy - 0.02 * std::cos(t), 0.1 + 0.01 * std::sin(2 * t), 4e-4,
        1e-5, 0, 4e-4, 0, 1e-4, 1.0 + std::sin(t) * 0.8, std::min(k / 10, c.n_landmarks));
  }
  write_file(dir / "robots.csv", robots);
  if (c.nn) write_file(dir / "nn.csv", nn);
  if (c.formation) write_file(dir / "formation.csv", form);
  if (c.slam) write_file(dir / "slam.csv", slam);

  std::string lm = "id,x_true,y_true,x_est,y_est,cov_xx,cov_xy,cov_yy\n";
  std::string yaml_lm;
  for (int l = 0; l < c.n_landmarks; ++l) {
    const double x = 1.0 + 2.5 * l, y = (l % 2 ? 5.0 : -2.5);
    yaml_lm += fmt::format("{}[{}, {}]", l ? ", " : "", x, y);
    if (l == c.n_landmarks - 1)
      lm += fmt::format("{},{},{},nan,nan,nan,nan,nan\n", l, x, y);  // never mapped
    else
      lm +=
          fmt::format("{},{},{},{},{},{},{},{}\n", l, x, y, x + 0.05, y - 0.03, 0.01, 0.004, 0.02);
  }
  lm += "-1,nan,nan,7.5,7.0,0.04,0,0.01\n";  // spurious map entry
  if (c.landmarks) write_file(dir / "landmarks.csv", lm);

  write_file(
      dir / "scenario.yaml",
      fmt::format("name: synthetic\nduration: {}\nrobot:\n  body_radius: {}\n  lookahead: {}\n"
                  "formation: {{spacing: {}, sensing_range: 4.0}}\nworld:\n  landmarks: [{}]\n"
                  "  obstacles:\n    - {{center: [6.0, -1.0], radius: 0.7}}\n    - {{center: "
                  "[-1.0, 4.0], radius: 0.5}}\n",
                  (c.ticks - 1) * c.dt, c.body_radius, c.lookahead,
                  2.0 * c.rho * std::sin(kPi / c.followers), yaml_lm));
  write_file(
      dir / "metrics.json",
      fmt::format(R"({{"scenario": "synthetic", "seed": 1, "sim_time_s": {}, "wall_time_s": 0.2,
 "formation": {{"followers": {}, "target_radius_m": {}, "spacing_m": {}, "radius_error_rms_m": 0.001,
   "radius_error_final_max_m": 0.002, "spacing_error_final_max_m": 0.003, "time_to_formation_s": 4.25,
   "min_robot_distance_m": 1.5, "collisions": 0}},
 "tracking": {{"rms_m": 0.01, "final_max_m": 0.02}},
 "slam": {{"enabled": true, "pose_rmse_m": 0.02, "heading_rmse_rad": 0.01, "nees_mean": 1.0,
   "landmarks_true": {}, "landmarks_mapped": {}, "landmark_rmse_m": 0.05}},
 "control": {{"torque_rms_nm": 3.0, "saturation_fraction": 0.0}}}}
)",
                  (c.ticks - 1) * c.dt, c.followers * c.groups, c.rho,
                  2.0 * c.rho * std::sin(kPi / c.followers), c.n_landmarks, c.n_landmarks - 1));
  return n;
}

/// Adds events.csv (follower 2 stops at 4 s, follower 3 is removed at 6.5 s, the landmark sensor
/// is out over [6, 8] s) and messages.csv (the leader sends every 0.1 s, 0.2 s of latency, every
/// third message lost) to a synthetic run folder.
inline void write_synthetic_events(const std::filesystem::path& dir) {
  write_file(dir / "events.csv",
             "t_s,t_end_s,kind,robot,successor\n4,nan,stop,2,-1\n6,8,sensor_outage,0,-1\n"
             "6.5,nan,remove,3,-1\n");
  std::string messages = "t_sent_s,t_arrival_s,group,leader,status\n";
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    if (k % 3 == 2)
      messages += fmt::format("{:.9g},nan,0,0,lost\n", t);
    else
      messages += fmt::format("{:.9g},{:.9g},0,0,delivered\n", t, t + 0.2);
  }
  write_file(dir / "messages.csv", messages);
}

}  // namespace fleetform::plot::test
