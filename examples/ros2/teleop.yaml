# A leader driven from ROS 2's /leader/cmd_vel, three followers in formation around it
# (docs/ros2.md): fleetform run examples/ros2/teleop.yaml --ros2
name: ros2-teleop
description: a leader driven by cmd_vel over ROS 2, three followers keep their triangle
duration: 600
leader: {start: [0, 0, 0], control: {source: ros2}}
formation: {spacing: 2.5}
followers:
  - {start: [-1, 1, 0]}
  - {start: [-1, -1, 0]}
  - {start: [-2, 0, 0]}
