name: corridor
description: "Four followers keep a square around a leader driving down a walled corridor lined with pillars"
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
  start: [0.0, 0.0, 0.0]
  path: {type: waypoints, waypoints: [[0.8, 0.0], [40.0, 0.0]], speed: 0.3}
followers:
  - start: [-1.2, -1.2, 0.0]
  - start: [-1.2, 1.2, 0.0]
  - start: [-2.8, -0.7, 0.0]
  - start: [-2.8, 0.7, 0.0]
formation: {spacing: 2.0, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0}
world:
  bounds: [[-6.0, -4.0], [46.0, 4.0]]
  obstacles:
    # The corridor's walls, 7 m apart, 0.2 m thick.
    - {wall: [[-5.0, -3.5], [45.0, -3.5]], thickness: 0.2}
    - {wall: [[-5.0, 3.5], [45.0, 3.5]], thickness: 0.2}
    # Square pillars against the walls, reaching to 1.8 m off the centre line, every 6 m on
    # alternate sides; round columns between them.
    - {polygon: [[5.0, 1.8], [5.8, 1.8], [5.8, 3.4], [5.0, 3.4]]}
    - {polygon: [[11.0, -3.4], [11.8, -3.4], [11.8, -1.8], [11.0, -1.8]]}
    - {polygon: [[17.0, 1.8], [17.8, 1.8], [17.8, 3.4], [17.0, 3.4]]}
    - {polygon: [[23.0, -3.4], [23.8, -3.4], [23.8, -1.8], [23.0, -1.8]]}
    - {polygon: [[29.0, 1.8], [29.8, 1.8], [29.8, 3.4], [29.0, 3.4]]}
    - {polygon: [[35.0, -3.4], [35.8, -3.4], [35.8, -1.8], [35.0, -1.8]]}
    - {center: [8.4, -2.9], radius: 0.4}
    - {center: [20.4, -2.9], radius: 0.4}
    - {center: [32.4, -2.9], radius: 0.4}
