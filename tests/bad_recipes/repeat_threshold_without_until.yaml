# expect: 4:5: repeat: 'threshold' goes with 'until'
name: a threshold with nothing to watch
steps:
  - repeat: {steps: [{wait: 1s}], max: 3, threshold: 0.5}
