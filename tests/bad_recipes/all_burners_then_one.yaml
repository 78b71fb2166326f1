# expect: 10:11: burner 'front_left' is also used by branch 1 of this parallel block
# expect: 11:11: burner 'all' is also used by branch 1 of this parallel block
# Branch 1 switches every burner, with a burner of its own before; each later branch meets it, and the
# earliest branch is named, whichever burner it held first.
name: all burners, then one
steps:
  - parallel:
      - - stove: {burner: back_left, power: low}
        - stove: {burner: all, power: off}
      - - stove: {burner: front_left, power: high}
      - - stove: {burner: all, power: off}
