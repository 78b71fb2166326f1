# expect: 4:5: expected a non-empty list of steps
name: on failure, nothing, written before its step
steps:
  - on_failure: []
    confirm: Is the pan on the burner?
  - wait: 1s
