# expect: 4:10: params.heat.type: Input should be 'string', 'integer', 'number' or 'duration' (got 'power')
name: a parameter of no known type
params:
  heat: {type: power, default: high}
steps:
  - stove: {burner: front_left, power: $heat}
