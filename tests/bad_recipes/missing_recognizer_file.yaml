# expect: 5:3: recognizer 'water_boiling':
# expect: 5:3: no such recognizer file
name: missing recognizer file
recognizers:
  water_boiling: nowhere/water_boiling.yaml
steps:
  - wait_until: {recognizer: water_boiling}
