# expect: 10:11: burner 'front_left' is also used by branch 1 of this parallel block; parallel branches may not share a burner
# Only the shared burner clashes: branch 1 uses its own burner twice, branch 3 another burner.
name: shared burner
steps:
  - parallel:
      - - stove: {burner: front_left, power: high}
        - wait: 1min
        - stove: {burner: front_left, power: low}
      - - wait: 30s
        - stove: {burner: front_left, power: off}
      - - stove: {burner: back_right, power: medium}
