# expect: 6:57: repeat.max: Input should be greater than or equal to 1 (got 0)
name: repeat bad max
encoder: openclip:ViT-B-32/openai
recognizers: {water_boiling: ok.yaml}
steps:
  - repeat: {steps: [{wait: 1s}], until: water_boiling, max: 0}
