name: minimal
robots:
  - start: [0, 0, 0]
    path: {type: circle, center: [0, 0], radius: 2, speed: 0.5}
