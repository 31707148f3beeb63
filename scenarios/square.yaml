name: square
description: "Four followers hold a square around a leader that drives a looping rounded rectangle"
duration: 120.0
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
  start: [3.7, 0.0, 0.0]   # the looping fillet path starts where the first segment leaves the corner at (2, 0)
  path: {type: waypoints, waypoints: [[2.0, 0.0], [16.0, 0.0], [16.0, 10.0], [2.0, 10.0]], loop: true, speed: 0.3, corner_radius: 2.5}
followers:
  - start: [1.5, -1.4, 0.0]
  - start: [1.5, 1.4, 0.0]
  - start: [-0.1, -0.7, 0.0]
  - start: [-0.1, 0.7, 0.0]
formation: {spacing: 2.0, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0}
