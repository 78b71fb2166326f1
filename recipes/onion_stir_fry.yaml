name: Onion stir-fry
description: Stir chopped onion in a hot pan, one look after each stir, until it is cooked.
encoder: openclip:cookbot-sim
recognizers:
  onion_cooked: ../weights/onion_cooked.yaml
needs: [pan, onion, spatula]
params:
  strokes: {type: integer, default: 2, description: strokes of the spatula between two looks}
steps:
  - stove: {burner: front_right, power: high}
  - robot: {do: pick, object: spatula, arm: left}
  - repeat:                           # the onion protocol: stir, then one frame, until cooked
      steps:
        - robot: {do: stir, target: pan, times: $strokes, arm: left}
        - robot: {do: move, pose: tuck, arm: left}   # out of the camera's view for its frame
      until: onion_cooked
      read: after_each
      max: 400
      timeout: 30min
  - stove: {burner: front_right, power: off}
