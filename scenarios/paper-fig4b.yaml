name: paper-fig4b
description: "Paper Fig. 4b: static leader (centre at (4.2, 2.7)), three followers start clustered near (1, 1), travel and form a triangle"
duration: 40.0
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
  start: [4.9066, 3.0755, -2.0593]   # control point (formation centre) at (4.2, 2.7), facing the followers
followers:
  - start: [0.3938, 0.65, 0.0]
  - start: [1.6062, 0.65, 0.0]
  - start: [1.0, 1.7, 0.0]
formation: {spacing: 2.1, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0}
