name: slam-outage
description: "Paper Fig. 6 with a 15 s blind stretch of the landmark sensor (40-55 s): the EKF only predicts, its covariance grows, and it re-localises when the landmarks return"
duration: 110.0
seed: 1
dt: {physics: 0.001, control: 0.01, log: 0.05}
robot:
  friction: {viscous: 2.0, coulomb: 1.0}
  disturbance: {amplitude: 1.0, frequency: 0.5}
control:
  kinematic: {type: lookahead, kp: 1.0}
  dynamic: {type: nn_velocity}
leader:
  type: robot
  start: [3.7, 0.0, 0.0]   # the looping fillet path starts where its first segment leaves the corner at (2, 0)
  path: {type: waypoints, waypoints: [[2.0, 0.0], [16.0, 0.0], [16.0, 10.0], [2.0, 10.0]], loop: true, speed: 0.4, corner_radius: 2.5}
  slam:
    enabled: true
    association: known
    sensor: {range: 6.0, fov_deg: 360, range_noise: 0.05, bearing_noise_deg: 1.0, rate: 10, outages: [[40.0, 55.0]]}
    odometry_noise: 0.03
followers:
  - start: [1.5, -1.2, 0.0]
  - start: [1.5, 1.2, 0.0]
  - start: [0.0, 0.0, 0.0]
formation: {spacing: 2.1, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0}
world:
  landmarks: [[7.86, 6.2], [19.18, 4.31], [-0.74, 1.07], [-0.82, 11.19], [13.64, -4.16], [12.69, 7.31], [9.68, -3.81], [3.94, -3.6], [-1.25, 7.59], [20.14, 10.16], [10.42, 3.95], [4.3, 12.7], [5.92, 4.06], [14.75, 13.81], [1.72, 14.0], [7.11, -2.92], [19.02, -0.92], [18.62, 12.42], [12.0, 2.65], [11.75, 13.41], [18.74, 8.2], [7.61, 12.83], [-1.01, 3.82], [16.42, -3.72], [5.53, 7.4], [18.66, 1.32], [1.54, -3.59], [-1.79, -1.09], [9.56, 13.75], [11.49, -2.7]]
