name: comms-degraded
description: "Paper Fig. 5b over a poor radio: the leader broadcast arrives 0.2 s late, at 10 Hz, with 30 % packet loss"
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
formation: {spacing: 2.0, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0}
communication: {latency: 0.2, rate: 10.0, loss: 0.3, timeout: 1.0}
