# expect: 3:1: params: a mapping of each parameter's name to its type and default
name: params as a list (it was dropped without a word, and --set then said the recipe declares none)
params:
  - blanch: {type: duration, default: 3min}
steps:
  - wait: 1s
