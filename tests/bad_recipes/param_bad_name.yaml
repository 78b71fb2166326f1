# expect: 4:3: params: '2x' cannot be a parameter's name
name: a parameter no step can name
params:
  2x: {type: integer, default: 2}
steps:
  - wait: 1s
