# expect: 6:11: burner 'all' is also used by branch 1 of this parallel block
name: all burners clash
steps:
  - parallel:
      - - stove: {burner: back_left, power: low}
      - - stove: {burner: all, power: off}
