name: office-map
description: "A leader with a lidar leads two small robots (0.2 m bodies) down the 2 m corridor of an office occupancy map (scenarios/maps/office.yaml); the followers ride 0.6 m either side of it"
duration: 50.0
seed: 1
dt: {physics: 0.001, control: 0.01, log: 0.05}
robot:
  half_track: 0.15
  lookahead: 0.4
  body_radius: 0.2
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
formation: {spacing: 1.2, sensing_range: 3.0, attraction_gain: 2.0, repulsion_gain: 2.0, obstacle_safety_distance: 0.15}
world:
  map: maps/office.yaml  # relative to this file
output:
  scans_every: 4
