# expect: 6:3: recognizer 'water_boiling':
# expect: 6:3: no such recognizer file
name: missing recognizer file
encoder: openclip:ViT-B-32/openai
recognizers:
  water_boiling: nowhere/water_boiling.yaml
steps:
  - wait_until: {recognizer: water_boiling}
