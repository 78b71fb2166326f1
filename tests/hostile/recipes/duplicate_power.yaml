# expect: 4:46: duplicate key 'power' (first at line 4)
name: duplicate power
steps:
  - stove: {burner: front_left, power: high, power: off}
