# expect: 3:1: expected a non-empty list of steps
name: no steps
steps: []
