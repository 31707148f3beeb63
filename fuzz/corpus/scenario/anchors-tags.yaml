name: !!str anchors
robot: &r {mass: 12, friction: {viscous: 1}}
control:
  dynamic: {type: pd, k4: [10, 5]}
  nominal: *r
robots:
  - &entry
    start: [0, 0, 0]
    path: {type: figure8, radius: 2}
  - <<: *entry
    name: second
? [complex, key]
: value
---
second: document
