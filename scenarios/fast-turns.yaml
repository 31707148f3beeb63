name: fast-turns
description: "Fast figure-eight (mean 0.8 m/s) with the centre of mass 0.2 m ahead of the axle and Coulomb friction that reverses with every turn: state-dependent forces for the NN's hidden layer"
duration: 60.0
seed: 1
dt: {physics: 0.001, control: 0.01, log: 0.05}
robot:
  com_offset: 0.2
  friction: {viscous: 2.0, coulomb: 3.0}
  disturbance: {amplitude: 1.0, frequency: 0.5}
control:
  kinematic: {type: lookahead, kp: 1.0}
  dynamic: {type: nn_point}
robots:
  - name: racer
    start: [-0.8, 0.0, 0.785]
    path: {type: figure8, center: [0.0, 0.0], radius: 4.0, speed: 0.8}
