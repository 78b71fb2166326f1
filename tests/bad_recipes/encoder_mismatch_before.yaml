# expect: 5:3: recognizer 'water_boiling' was calibrated with encoder 'openclip:ViT-B-32/openai', but this recipe uses 'openclip:ViT-B-32/laion2b_s34b_b79k'
name: encoder mismatch, the recipe's sorting first
encoder: openclip:ViT-B-32/laion2b_s34b_b79k
recognizers:
  water_boiling: ok.yaml
steps:
  - wait_until: {recognizer: water_boiling}
