# expect: 4:5: parallel takes a list of at least two branches
name: one branch
steps:
  - parallel:
      - - wait: 1s
