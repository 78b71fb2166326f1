# expect: 8:7: unknown recognizer 'onion_cooked' (declare it under 'recognizers')
name: repeat until an undeclared recognizer
encoder: openclip:ViT-B-32/openai
recognizers: {water_boiling: ok.yaml}
steps:
  - repeat:
      steps: [{robot: {do: stir, target: pan}}]
      until: onion_cooked
      max: 40
