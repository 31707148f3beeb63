scenario: ./no-such-file.yaml
seeds: 0
duration: -1
parameters:
  "a..b": [1]
  "x[": []
  robot.mass: 5
random: {count: 2000000, ranges: {robot.mass: [3, 1]}}
