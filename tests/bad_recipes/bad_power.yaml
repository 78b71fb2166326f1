# expect: 4:33: stove.power: Input should be 'off', 'low', 'medium' or 'high' (got 'hot')
name: bad power
steps:
  - stove: {burner: front_left, power: hot}
