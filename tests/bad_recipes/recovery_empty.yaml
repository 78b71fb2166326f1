# expect: 5:5: expected a non-empty list of steps
name: on failure, nothing
steps:
  - robot: {do: pick, object: spatula}
    on_failure: []
  - wait: 1s
