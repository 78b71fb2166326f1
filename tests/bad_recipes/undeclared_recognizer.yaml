# expect: 5:18: unknown recognizer 'butter_melted' (declare it under 'recognizers')
name: undeclared recognizer
recognizers: {water_boiling: ok.yaml}
steps:
  - wait_until: {recognizer: butter_melted}
