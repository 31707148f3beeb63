name: cycle
robot: &r
  mass: 10
  more: {x: *r}
list: &a [1, *a]
