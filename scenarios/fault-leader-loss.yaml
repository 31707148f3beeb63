name: fault-leader-loss
description: "The leader stops at 45 s; follower1 takes over its path and the other four re-form around it"
duration: 100.0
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
  start: [1.2, 2.0, 0.0]
  path: {type: waypoints, waypoints: [[2.0, 2.0], [14.0, 2.0], [14.0, 10.0], [24.0, 10.0]], speed: 0.3, corner_radius: 2.0}
followers:
  - start: [-1.0, 0.4, 0.0]
  - start: [-1.0, 3.6, 0.0]
  - start: [-2.4, 1.2, 0.0]
  - start: [-2.4, 2.8, 0.0]
  - start: [-3.8, 2.0, 0.0]
formation: {spacing: 2.1, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0}
faults:
  - {robot: leader, at: 45.0, kind: stop, successor: follower1}
