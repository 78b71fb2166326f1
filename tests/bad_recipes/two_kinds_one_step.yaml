# expect: 4:5: a step is a mapping with one key, its kind
name: two kinds in one step
steps:
  - {wait: 3min, stove: {burner: front_left, power: high}}
