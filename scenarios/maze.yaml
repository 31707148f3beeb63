name: maze
description: "A navigating leader and three followers drive into a dead end the leader did not know: its lidar finds the closed end, it re-plans round the wall and reaches the goal"
duration: 100.0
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
  start: [0.0, 0.0, 0.0]
  lidar: {beams: 120, fov_deg: 360, range: 5.0, range_noise: 0.01, rate: 10}
  navigation: {goals: [[16.0, 0.0]], map: unknown, grid_resolution: 0.05, clearance: formation}
followers:
  - start: [-0.8, -0.6, 0.0]
  - start: [-0.8, 0.6, 0.0]
  - start: [-1.4, 0.0, 0.0]
formation: {spacing: 1.2, sensing_range: 3.0, attraction_gain: 2.0, repulsion_gain: 2.0}
world:
  bounds: [[-3.0, -7.0], [19.0, 7.0]]
  obstacles:
    # A pocket open towards the start: the straight line to the goal runs into its closed end,
    # which the 5 m lidar sees only once the whole formation is inside.
    - {wall: [[3.0, 3.0], [10.0, 3.0]], thickness: 0.2}
    - {wall: [[3.0, -3.0], [10.0, -3.0]], thickness: 0.2}
    - {wall: [[10.0, -3.0], [10.0, 3.0]], thickness: 0.2}
    # Behind the pocket a second wall, open only at its upper end.
    - {wall: [[13.0, -7.0], [13.0, 4.5]], thickness: 0.2}
output:
  scans_every: 10
