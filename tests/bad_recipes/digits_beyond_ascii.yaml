# expect: 7:3: params.strokes: an integer parameter takes a whole number (got '1_000')
# expect: 8:3: params.share: a number parameter takes a number (got '٣.٥')
# expect: 10:5: wait: bad duration '١٠s'
# expect: 11:5: wait: bad duration '３min'
name: numbers that Python reads and YAML does not (Arabic-Indic and full-width digits, underscores)
params:
  strokes: {type: integer, default: '1_000'}
  share: {type: number, default: '٣.٥'}
steps:
  - wait: ١٠s
  - wait: "３min"
  - robot: {do: stir, target: pan, times: $strokes}
