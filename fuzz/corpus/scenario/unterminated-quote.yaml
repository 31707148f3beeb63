name: "quote
duration: 10
robots:
  - start: [0, 0, 0]
