# expect: 7:5: unknown step kind 'boil' (expected one of: stove, robot, wait, wait_until, sequence, parallel, repeat, retry, confirm)
name: unknown kind
encoder: openclip:ViT-B-32/openai
recognizers: {water_boiling: ok.yaml}
steps:
  - stove: {burner: front_left, power: high}
  - boil: {minutes: 5}
