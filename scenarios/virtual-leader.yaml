name: virtual-leader
description: "A virtual leader (a reference point, no body) drives a 6 m circle; five followers in virtual_point reference mode hold a pentagon around it"
duration: 120.0
seed: 1
dt: {physics: 0.001, control: 0.01, log: 0.05}
robot:
  friction: {viscous: 2.0, coulomb: 1.0}
  disturbance: {amplitude: 1.0, frequency: 0.5}
control:
  kinematic: {type: lookahead, kp: 1.0}
  dynamic: {type: nn_point}
leader:
  type: virtual
  start: [6.0, 0.0, 1.5708]
  path: {type: circle, center: [0.0, 0.0], radius: 6.0, speed: 0.3}
followers:
  - start: [3.0, -2.0, 1.5708]
  - start: [4.5, -2.0, 1.5708]
  - start: [6.0, -2.0, 1.5708]
  - start: [7.5, -2.0, 1.5708]
  - start: [9.0, -2.0, 1.5708]
formation: {spacing: 2.0, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0, reference_mode: virtual_point}
