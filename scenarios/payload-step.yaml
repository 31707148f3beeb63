name: payload-step
description: "One robot on a 3 m circle picks up a 10 kg payload at t = 40 s (mass +100 %, inertia +60 %) that no controller is told about"
duration: 100.0
seed: 1
dt: {physics: 0.001, control: 0.01, log: 0.05}
robot:
  friction: {viscous: 2.0, coulomb: 1.0}
  disturbance: {amplitude: 1.0, frequency: 0.5}
  payload: {time: 40.0, mass: 10.0, inertia: 3.0}
control:
  kinematic: {type: lookahead, kp: 1.0}
  dynamic: {type: nn_velocity}
robots:
  - name: carrier
    start: [3.0, -0.8, 1.5708]
    path: {type: circle, center: [0.0, 0.0], radius: 3.0, speed: 0.5}
