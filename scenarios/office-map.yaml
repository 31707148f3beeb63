name: office-map
description: "A leader with a lidar leads two small followers down the corridor of an office occupancy map (scenarios/maps/office.yaml)"
duration: 50.0
seed: 1
dt: {physics: 0.001, control: 0.01, log: 0.05}
robot:
  half_track: 0.25
  lookahead: 0.4
  body_radius: 0.3
  friction: {viscous: 2.0, coulomb: 1.0}
control:
  kinematic: {type: lookahead, kp: 1.0}
  dynamic: {type: nn_velocity}
leader:
  type: robot
  start: [3.0, 6.0, 0.0]
  path: {type: waypoints, waypoints: [[3.4, 6.0], [18.0, 6.0]], speed: 0.3}
  lidar: {beams: 180, fov_deg: 360, range: 6.0, range_noise: 0.01, rate: 10}
followers:
  - start: [1.6, 5.55, 0.0]
  - start: [1.6, 6.45, 0.0]
formation: {spacing: 1.5, sensing_range: 3.0, attraction_gain: 2.0, repulsion_gain: 2.0, obstacle_safety_distance: 0.35}
world:
  map: maps/office.yaml  # relative to this file
output:
  scans_every: 4
