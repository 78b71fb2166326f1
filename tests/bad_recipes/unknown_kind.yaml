# expect: 6:5: unknown step kind 'boil' (expected one of: stove, robot, wait, wait_until, sequence, parallel)
name: unknown kind
recognizers: {water_boiling: ok.yaml}
steps:
  - stove: {burner: front_left, power: high}
  - boil: {minutes: 5}
