# expect: 4:5: repeat: a repeat needs 'until' (a recognizer), 'max' (passes), or both
name: repeat unbounded
steps:
  - repeat: {steps: [{robot: {do: stir, target: pan}}]}
