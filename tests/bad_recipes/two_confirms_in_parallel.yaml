# expect: 6:11: operator 'person' is also used by branch 1 of this parallel block; parallel branches may not share an operator
name: two questions at once
steps:
  - parallel:
      - - confirm: Put the egg in the pan
      - - confirm: Put the onion in the pan
