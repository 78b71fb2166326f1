# expect: 11:11: camera 'head' is also used by branch 1 of this parallel block; parallel branches may not share a camera
# A repeat until a recognizer reads the head camera for all its passes; one without 'until' does not.
name: a repeat until beside a wait_until
encoder: openclip:ViT-B-32/openai
recognizers: {water_boiling: ok.yaml}
steps:
  - parallel:
      - - repeat: {until: water_boiling, steps: [{robot: {do: stir, target: pan}}]}
      - - repeat: {max: 3, steps: [{wait: 1s}]}
        - wait: 1s
        - wait_until: {recognizer: water_boiling}
