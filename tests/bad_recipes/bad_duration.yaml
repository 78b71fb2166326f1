# expect: 5:5: wait: bad duration '3 minutes'
name: bad duration
steps:
  - stove: {burner: front_left, power: high}
  - wait: 3 minutes
