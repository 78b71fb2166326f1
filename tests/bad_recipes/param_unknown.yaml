# expect: 7:13: unknown parameter '$burner' (declared: blanch)
# expect: 9:5: unknown parameter '$soon' (declared: blanch)
name: an undeclared parameter, each one problem (not a second 'bad duration' for the same value)
params:
  blanch: {type: duration, default: 3min}
steps:
  - stove: {burner: $burner, power: high}
  - wait: $blanch
  - wait: $soon
