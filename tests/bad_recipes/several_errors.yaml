# expect: 6:5: unknown step kind 'fry'
# expect: 7:5: wait: bad duration 'later'
# expect: 8:33: stove.power: Input should be
name: several errors
steps:
  - fry: {}
  - wait: later
  - stove: {burner: front_left, power: max}
