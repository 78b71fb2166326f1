# expect: 6:13: unknown parameter '$burner' (declared: blanch)
name: an undeclared parameter
params:
  blanch: {type: duration, default: 3min}
steps:
  - stove: {burner: $burner, power: high}
  - wait: $blanch
