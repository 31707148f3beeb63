name: slam-unknown
description: "Fig. 6 with unknown data association: Mahalanobis nearest neighbour, chi-square gate, 40 generated landmarks"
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
    association: nearest
    sensor: {range: 6.0, fov_deg: 360, range_noise: 0.05, bearing_noise_deg: 1.0, rate: 10}
    odometry_noise: 0.03
followers:
  - start: [1.5, -1.2, 0.0]
  - start: [1.5, 1.2, 0.0]
  - start: [0.0, 0.0, 0.0]
formation: {spacing: 2.1, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0}
world:
  generate_landmarks: {count: 40, min_corner: [-3.0, -5.0], max_corner: [21.0, 15.0], min_separation: 2.5}
