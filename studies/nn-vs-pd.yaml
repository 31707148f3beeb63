name: nn-vs-pd
description: "NN against PD (and the NN point controller) on a circle, for three unknown masses, 5 seeds each"
scenario: track-circle
duration: 40
seeds: 5
parameters:
  control.dynamic.type: [pd, nn_velocity, nn_point]
  robot.mass: [10, 15, 20]
keep_runs: failed
