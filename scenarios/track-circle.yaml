name: track-circle
description: "One robot, NN velocity control, tracks a 3 m circle at 0.5 m/s under unknown friction and disturbance"
duration: 80.0
seed: 1
dt: {physics: 0.001, control: 0.01, log: 0.05}
robot:
  friction: {viscous: 2.0, coulomb: 1.0}
  disturbance: {amplitude: 1.0, frequency: 0.5}
control:
  kinematic: {type: lookahead, kp: 1.0}
  dynamic: {type: nn_velocity}
robots:
  - name: tracker
    start: [3.0, -1.0, 1.5708]
    path: {type: circle, center: [0.0, 0.0], radius: 3.0, speed: 0.5}
