# expect: 6:45: wait_until.threshold: Input should be less than or equal to 1 (got 8)
name: bad threshold
encoder: openclip:ViT-B-32/openai
recognizers: {water_boiling: ok.yaml}
steps:
  - wait_until: {recognizer: water_boiling, threshold: 8}
