# expect: 4:3: params.blanch: bad duration 'soon'
name: a parameter whose default is not its type
params:
  blanch: {type: duration, default: soon}
steps:
  - wait: $blanch
