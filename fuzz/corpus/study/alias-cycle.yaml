scenario: square
parameters: &p
  robot.mass: [10, 12]
  again: *p
self: &s [*s]
