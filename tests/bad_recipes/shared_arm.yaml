# expect: 7:13: arm 'right' is also used by branch 1 of this parallel block; parallel branches may not share an arm
name: shared arm
steps:
  - parallel:
      - - robot: {do: stir, target: pan, times: 3}
      - - sequence:
          - robot: {do: pick, object: spatula}
