# expect: 8:11: burner 'front_left' is also used by branch 1 of this parallel block; parallel branches may not share a burner
name: shared burner
steps:
  - parallel:
      - - stove: {burner: front_left, power: high}
        - wait: 1min
      - - wait: 30s
        - stove: {burner: front_left, power: off}
