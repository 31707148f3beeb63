# Three real TurtleBot 3 (Burger) robots keep a triangle around a virtual leader that drives a slow
# circle; fleetform reads /tb3_N/odom and sends /tb3_N/cmd_vel (docs/ros2.md "Real robots").
#   fleetform run examples/ros2/turtlebots.yaml --ros2 --ros-network
# Each robot's odometry frame starts where its `start` puts it: place the robots there (x, y in m,
# heading in rad) before the run, or edit the starts to where they stand.
name: turtlebots
description: "Three real TurtleBot 3 robots (hardware: ros2) around a virtual leader on a 1.5 m circle"
duration: 300
robot: {body_radius: 0.11, half_track: 0.08, lookahead: 0.12}   # a Burger: 0.14 x 0.18 m
control:
  kinematic: {type: lookahead, kp: 0.5}   # gentle; every command is also kept within the
                                          # Burger's 0.22 m/s, 2.84 rad/s (hardware_max_*)
leader:
  type: virtual
  start: [1.5, 0.0, 1.5708]
  path: {type: circle, center: [0.0, 0.0], radius: 1.5, speed: 0.08}
# max_speed caps the followers' desired points at 0.15 m/s: a simulated run of this file (hardware
# none, dynamic kinematic) forms the triangle in 10 s, |v| <= 0.15 m/s, |omega| <= 0.44 rad/s.
formation: {spacing: 0.8, sensing_range: 2.0, obstacle_safety_distance: 0.2, max_speed: 0.15}
followers:
  - {name: tb3_0, start: [1.5, -0.8, 1.5708], hardware: ros2, hardware_timeout: 1.0,
     hardware_max_speed: 0.22, hardware_max_turn_rate: 2.84}
  - {name: tb3_1, start: [2.2, -0.4, 1.5708], hardware: ros2, hardware_timeout: 1.0,
     hardware_max_speed: 0.22, hardware_max_turn_rate: 2.84}
  - {name: tb3_2, start: [0.8, -0.4, 1.5708], hardware: ros2, hardware_timeout: 1.0,
     hardware_max_speed: 0.22, hardware_max_turn_rate: 2.84}
