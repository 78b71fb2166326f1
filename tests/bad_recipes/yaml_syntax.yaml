# expect: 5:7: not valid YAML
name: broken yaml
steps:
  - stove: {burner: front_left, power: high
- wait: 3min
