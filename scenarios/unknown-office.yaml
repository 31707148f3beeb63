name: unknown-office
description: "A navigating leader maps two rooms it does not know from its lidar and leads a pentagon (0.2 m bodies, rho = 1.02 m) through a 1.4 m doorway in column (formation.adapt: column), then to a second goal"
duration: 70.0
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
  start: [2.5, 4.0, 0.0]
  lidar: {beams: 120, fov_deg: 360, range: 5.0, range_noise: 0.01, rate: 10}
  navigation: {goals: [[12.0, 4.0], [13.5, 6.0]], map: unknown, grid_resolution: 0.05, clearance: formation, max_speed: 0.3}
followers:
  - start: [3.5, 4.0, 0.0]
  - start: [2.81, 4.95, 0.0]
  - start: [1.69, 4.59, 0.0]
  - start: [1.69, 3.41, 0.0]
  - start: [2.81, 3.05, 0.0]
formation:
  spacing: 1.2
  sensing_range: 3.0
  obstacle_safety_distance: 0.15
  adapt: {mode: column, min_radius: 0.6, margin: 0.15, ahead: 2.0, behind: 1.5, column_spacing: 0.9, column_hold: 0.5}
world:
  bounds: [[0.0, 0.0], [16.0, 8.0]]
  obstacles:
    # The wall between the two rooms, its doorway from y = 3.25 to 4.75 (1.4 m free between the
    # rounded wall ends).
    - {wall: [[8.0, 0.0], [8.0, 3.25]], thickness: 0.1}
    - {wall: [[8.0, 4.75], [8.0, 8.0]], thickness: 0.1}
