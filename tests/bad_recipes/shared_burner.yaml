# expect: 12:11: burner 'front_right' is also used by branch 2 of this parallel block; parallel branches may not share a burner
# Only the shared burner clashes: branch 1 uses its own burner twice (one that sorts before the others), and
# branch 3 the burner of branch 2.
name: shared burner
steps:
  - parallel:
      - - stove: {burner: back_left, power: high}
        - wait: 1min
        - stove: {burner: back_left, power: low}
      - - stove: {burner: front_right, power: medium}
      - - wait: 30s
        - stove: {burner: front_right, power: off}
