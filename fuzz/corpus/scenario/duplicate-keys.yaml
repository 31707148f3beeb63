name: dup
duration: 10
duration: 20
robot: {mass: 10, mass: 12}
robots:
  - start: [0, 0, 0]
    path: {type: hold}
