# expect: 5:45: wait_until.timeout: bad duration 'soon'
name: bad timeout
recognizers: {water_boiling: ok.yaml}
steps:
  - wait_until: {recognizer: water_boiling, timeout: soon}
