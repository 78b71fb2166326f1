# expect: 5:1: duplicate key 'steps' (first at line 3)
name: duplicate steps
steps:
  - stove: {burner: front_left, power: high}
steps:
  - wait: 1s
