# expect: 4:5: a step is a mapping with one key, its kind
name: not a mapping step
steps:
  - wait 3min
