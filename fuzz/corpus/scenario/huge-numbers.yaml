name: huge
duration: 1e400
seed: 18446744073709551616
dt: {physics: 1e-300, control: 1e300, log: .inf}
squads: {count: 2147483648, columns: -1, offset: [.nan, -.inf]}
robot: {mass: 1e308}
robots:
  - start: [1e308, -1e308, 9223372036854775807]
    path: {type: circle, radius: 1e-320, speed: 0x10}
