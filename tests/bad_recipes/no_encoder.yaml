# expect: 3:1: recognizers need the encoder they were calibrated with
name: no encoder
recognizers: {water_boiling: ok.yaml}
steps:
  - wait_until: {recognizer: water_boiling}
