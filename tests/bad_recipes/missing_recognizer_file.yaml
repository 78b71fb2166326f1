# expect: 7:3: recognizer 'water_boiling':
# expect: 7:3: no such recognizer file
# expect: 8:3: recognizer 'butter_melted':
name: missing recognizer files
encoder: openclip:ViT-B-32/openai
recognizers:
  water_boiling: nowhere/water_boiling.yaml
  butter_melted: nowhere/butter_melted.yaml
steps:
  - wait_until: {recognizer: water_boiling}
  - wait_until: {recognizer: butter_melted}
