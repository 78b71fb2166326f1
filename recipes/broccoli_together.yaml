name: Blanched broccoli with butter, two arms at once
description: >
  The broccoli of broccoli.yaml, with the left arm fetching the spatula while the water heats, each
  grasp tried again if it slips, and the blanching time and stirring as parameters.
encoder: openclip:cookbot-sim
recognizers:
  water_boiling: ../weights/water_boiling.yaml
  butter_melted: ../weights/butter_melted.yaml
params:
  blanch: {type: duration, default: 3min, description: how long the broccoli stays in the boiling water}
  strokes: {type: integer, default: 8, description: strokes to toss the broccoli in the butter}
steps:
  - parallel:
      - - stove: {burner: front_left, power: high}
        - wait_until: {recognizer: water_boiling, timeout: 20min, on_timeout: abort}
      - - retry:
            attempts: 3
            steps: [{robot: {do: pick, object: spatula, arm: left}}]
  - retry:
      attempts: 3
      steps: [{robot: {do: pick, object: broccoli_sieve}}]
  - robot: {do: place, object: broccoli_sieve, into: pot}
  - wait: $blanch
  - retry:
      attempts: 3
      steps: [{robot: {do: pick, object: broccoli_sieve}}]
  - stove: {burner: front_left, power: off}
  - stove: {burner: front_right, power: medium}
  - wait_until: {recognizer: butter_melted, timeout: 10min}
  - robot: {do: pour, object: broccoli_sieve, into: pan}
  - robot: {do: stir, target: pan, times: $strokes, arm: left}
  - stove: {burner: all, power: off}
