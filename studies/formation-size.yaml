name: formation-size
description: "Time to formation, errors and collisions against the number of followers (2 to 10), 5 seeds each"
scenario: paper-fig4a
duration: 60
seeds: 5
overrides:
  followers: {count: 3, layout: cluster}
  formation.spacing: 2.6   # rho = L / (2 sin(pi / n)) >= 1.3 m leaves room for the leader at n = 2
parameters:
  followers.count: [2, 3, 4, 5, 6, 7, 8, 9, 10]
keep_runs: failed
