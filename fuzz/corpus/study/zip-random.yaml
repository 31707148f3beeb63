name: zip-random
scenario: track-circle
seeds: 2
zip:
  robot.mass: [10, 20, 30]
  robot.inertia: [1, 2]
random:
  count: 3
  seed: 7
  ranges:
    robots[0].path.speed: [0.1, 0.5]
    robot.friction.viscous: [1, 3]
keep_runs: sometimes
