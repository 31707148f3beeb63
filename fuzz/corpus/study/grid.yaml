name: grid
scenario: square
duration: 5
seeds: [1, 2, 2]
overrides:
  robot.mass: 12
  followers[0].start: [1, -1, 0]
parameters:
  control.dynamic.type: [pd, nn_velocity]
  formation.spacing: [1.5, 2.5]
keep_runs: all
