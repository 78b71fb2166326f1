# expect: 7:37: stove.power: Input should be 'off', 'low', 'medium' or 'high'
name: a bad step in an on_failure's short form
steps:
  - robot: {do: pick, object: spatula}
    on_failure:
      - wait: 1s
      - stove: {burner: front_left, power: hot}
  - wait: 1s
