# expect: 10:20: params.title.default: true and false are neither text nor numbers (quote them for text) (got false)
# expect: 12:21: params.strokes.default: true and false are neither text nor numbers (quote them for text) (got true)
# expect: 14:36: robot.times: true and false are not numbers (got true)
# expect: 15:13: retry.attempts: true and false are not numbers (got true)
# expect: 16:45: repeat.max: true and false are not numbers (got true)
# expect: 17:33: wait_until.threshold: true and false are not numbers (got true)
name: true and false where numbers go (pydantic read them as 1 and 0)
params:
  title:
    {type: string, default: false}
  strokes:
    {type: integer, default: true}
steps:
  - robot: {do: stir, target: pan, times: true}
  - retry: {attempts: true, steps: [{wait: 1s}]}
  - repeat: {steps: [{wait: 1s}], until: w, max: true}
  - wait_until: {recognizer: w, threshold: true}
