# expect: 7:7: on_failure.then: Input should be 'continue' or 'fail' (got 'retry')
name: on failure, then what
steps:
  - robot: {do: pick, object: spatula}
    on_failure:
      steps: [{robot: {do: move, pose: safe}}]
      then: retry
