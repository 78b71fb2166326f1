# expect: 6:45: wait_until.timeout: bad duration 'soon'
name: bad timeout
encoder: openclip:ViT-B-32/openai
recognizers: {water_boiling: ok.yaml}
steps:
  - wait_until: {recognizer: water_boiling, timeout: soon}
