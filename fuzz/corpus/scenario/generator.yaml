name: generated
leader:
  start: [0, 0, 0]
  path: {type: waypoints, waypoints: [[0, 0], [10, 0]], speed: 0.3}
followers: {count: 6, layout: random, radius: 4}
formation: {spacing: 2.0}
world:
  landmarks: [[1, 1], [5, 2]]
  generate_landmarks: {count: 5, min_corner: [-5, -5], max_corner: [5, 5], min_separation: 1}
  obstacles:
    - {center: [4, 4], radius: 0.5}
faults:
  - {robot: follower2, at: 5, kind: stop}
  - {robot: leader, at: 8, kind: remove, successor: follower1}
communication: {latency: 0.1, rate: 10, loss: 0.2, timeout: 1}
