name: bracket
robots:
  - start: [0, 0, 0
