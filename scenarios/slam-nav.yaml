name: slam-nav
description: "The paper's Fig. 6 field with walls: the EKF-SLAM leader maps the walls from its lidar at its estimated pose, plans round them to three goals and leads its three followers"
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
  start: [3.7, 0.0, 0.0]
  lidar: {beams: 120, fov_deg: 360, range: 6.0, range_noise: 0.01, rate: 10}
  navigation: {goals: [[16.0, 0.0], [16.0, 10.0], [3.0, 4.0]], map: unknown, clearance: formation}
  slam:
    enabled: true
    association: known
    sensor: {range: 6.0, fov_deg: 360, range_noise: 0.05, bearing_noise_deg: 1.0, rate: 10}
    odometry_noise: 0.03
followers:
  - start: [1.5, -1.2, 0.0]
  - start: [1.5, 1.2, 0.0]
  - start: [0.0, 0.0, 0.0]
formation: {spacing: 2.1, sensing_range: 4.0, attraction_gain: 4.0, repulsion_gain: 4.0, max_speed: 0.8}
world:
  landmarks: [[7.86, 6.2], [19.18, 4.31], [-0.74, 1.07], [-0.82, 11.19], [13.64, -4.16], [12.69, 7.31], [9.68, -3.81], [3.94, -3.6], [-1.25, 7.59], [20.14, 10.16], [10.42, 3.95], [4.3, 12.7], [5.92, 4.06], [14.75, 13.81], [1.72, 14.0], [7.11, -2.92], [19.02, -0.92], [18.62, 12.42], [12.0, 2.65], [11.75, 13.41], [18.74, 8.2], [7.61, 12.83], [-1.01, 3.82], [16.42, -3.72], [5.53, 7.4], [18.66, 1.32], [1.54, -3.59], [-1.79, -1.09], [9.56, 13.75], [11.49, -2.7]]
  bounds: [[-4.0, -6.0], [22.0, 16.0]]
  obstacles:
    # Across the straight way to the first goal and across the way back to the last one: the
    # leader maps each one with its lidar and plans round it; the passage between them is 5 m wide.
    - {wall: [[9.0, -6.0], [9.0, 2.0]], thickness: 0.2}
    - {wall: [[9.0, 7.0], [9.0, 16.0]], thickness: 0.2}
output:
  scans_every: 10
