# expect: 4:13: retry.attempts: Input should be less than or equal to 100 (got 1000)
name: retry too many
steps:
  - retry: {attempts: 1000, steps: [{robot: {do: pick, object: spatula}}]}
