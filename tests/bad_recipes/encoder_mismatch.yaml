# expect: 6:3: recognizer 'water_boiling' was calibrated with encoder 'openclip:ViT-B-32/openai', but this recipe uses 'openclip:ViT-L-14/openai'
# The recipe's encoder sorts after the recognizer's (encoder_mismatch_before.yaml: before).
name: encoder mismatch
encoder: openclip:ViT-L-14/openai
recognizers:
  water_boiling: ok.yaml
steps:
  - wait_until: {recognizer: water_boiling}
