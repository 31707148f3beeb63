name: track-figure8
description: "One robot, NN point control, tracks a figure-eight (mean 0.4 m/s) under unknown friction and disturbance"
duration: 90.0
seed: 1
dt: {physics: 0.001, control: 0.01, log: 0.05}
robot:
  friction: {viscous: 2.0, coulomb: 1.0}
  disturbance: {amplitude: 1.0, frequency: 0.5}
control:
  kinematic: {type: lookahead, kp: 1.0}
  dynamic: {type: nn_point}
robots:
  - name: tracker
    start: [0.0, 0.0, 0.785]
    path: {type: figure8, center: [0.0, 0.0], radius: 4.0, speed: 0.4}
