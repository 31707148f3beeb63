name: fleet-1000-lidar
description: "The built-in fleet-1000 with a 64-beam lidar on every leader (docs/benchmarks.md): 250 squads (leader + 4 followers in a square) drive in a 25 x 10 block, 1,000 followers, full dynamics and NN control"
duration: 60.0
seed: 1
dt: {physics: 0.002, control: 0.01, log: 0.1}
robot:
  friction: {viscous: 2.0, coulomb: 1.0}
  disturbance: {amplitude: 1.0, frequency: 0.5}
control:
  kinematic: {type: lookahead, kp: 1.0}
  dynamic: {type: nn_velocity}
# One squad; `squads` lays out 250 copies of it (leader, its path and followers) on a grid with
# 9 m between neighbouring squads, so each squad's followers also see and avoid the next squad's.
leader:
  type: robot
  start: [1.2, 0.0, 0.0]
  path: {type: waypoints, waypoints: [[2.0, 0.0], [12.0, 0.0], [22.0, 6.0]], speed: 0.3, corner_radius: 3.0}
  lidar: {beams: 64, fov_deg: 360, range: 8.0, range_noise: 0.01, rate: 10}
followers:
  - start: [-0.8, -1.3, 0.0]
  - start: [-0.8, 1.3, 0.0]
  - start: [-2.2, -0.65, 0.0]
  - start: [-2.2, 0.65, 0.0]
formation: {spacing: 2.0, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0}
squads: {count: 250, columns: 25, offset: [9.0, 9.0]}
