# expect: 2:1: name: Field required
steps:
  - wait: 1s
