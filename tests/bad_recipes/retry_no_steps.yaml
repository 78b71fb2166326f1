# expect: 4:5: retry.steps: Field required
name: retry nothing
steps:
  - retry: {attempts: 3}
