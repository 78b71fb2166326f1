# expect: 10:11: this repeat watches 'water_boiling' with the head camera for all its passes; a step inside it may not read the camera too
name: a wait_until inside a repeat until
encoder: openclip:ViT-B-32/openai
recognizers: {water_boiling: ok.yaml}
steps:
  - repeat:
      until: water_boiling
      steps:
        - robot: {do: stir, target: pan}
        - wait_until: {recognizer: water_boiling}
