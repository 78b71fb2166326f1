# expect: 6:3: params: '2x' cannot be a parameter's name
# expect: 8:3: params: 'pan-size' cannot be a parameter's name
# The good names, sorting before and after the bad ones, stay parameters: the steps use them.
name: a parameter no step can name
params:
  2x: {type: integer, default: 2}
  cook: {type: duration, default: 1s}
  pan-size: {type: integer, default: 3}
  rest: {type: duration, default: 2s}
steps:
  - wait: $cook
  - wait: $rest
