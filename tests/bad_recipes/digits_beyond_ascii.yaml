# expect: 9:3: params.strokes: an integer parameter takes a whole number (got '1_000')
# expect: 10:3: params.share: a number parameter takes a number (got '٣.٥')
# expect: 12:5: wait: bad duration '١٠s'
# expect: 13:5: wait: bad duration '３min'
# expect: 15:36: robot.times: a number is written in the digits 0 to 9, without '_' (got '1_0')
# expect: 16:33: wait_until.threshold: a number is written in the digits 0 to 9, without '_' (got '٠.٥')
name: numbers that Python reads and YAML does not (Arabic-Indic and full-width digits, underscores)
params:
  strokes: {type: integer, default: '1_000'}
  share: {type: number, default: '٣.٥'}
steps:
  - wait: ١٠s
  - wait: "３min"
  - robot: {do: stir, target: pan, times: $strokes}
  - robot: {do: stir, target: pan, times: "1_0"}
  - wait_until: {recognizer: w, threshold: "٠.٥"}
