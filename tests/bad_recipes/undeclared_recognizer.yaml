# expect: 6:18: unknown recognizer 'butter_melted' (declare it under 'recognizers')
name: undeclared recognizer
encoder: openclip:ViT-B-32/openai
recognizers: {water_boiling: ok.yaml}
steps:
  - wait_until: {recognizer: butter_melted}
