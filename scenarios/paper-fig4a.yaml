name: paper-fig4a
description: "Paper Fig. 4a: static leader (centre at (1.6, 1.7)), three followers start clustered near (1, 1) and form a triangle"
duration: 40.0
seed: 1
dt: {physics: 0.001, control: 0.01, log: 0.05}
robot:
  friction: {viscous: 2.0, coulomb: 1.0}
  disturbance: {amplitude: 1.0, frequency: 0.5}
control:
  kinematic: {type: lookahead, kp: 1.0}
  dynamic: {type: nn_velocity}
# The leader's control point (the formation centre) is at (1.6, 1.7); it faces the followers so
# that its 1.1 m-wide body (centred on the axle, d = 0.8 m behind) stays clear of theirs.
leader:
  type: robot
  start: [2.1157, 2.3144, -2.2794]
followers:
  - start: [0.3938, 0.65, 0.0]
  - start: [1.6062, 0.65, 0.0]
  - start: [1.0, 1.7, 0.0]
formation: {spacing: 2.1, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0}
