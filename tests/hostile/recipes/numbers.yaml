# expect: 15:5: wait: Input should be greater than or equal to 0 (got -5)
# expect: 16:5: wait: Input should be greater than or equal to 0 (got '-5s')
# expect: 17:5: wait: Input should be a finite number (got nan)
# expect: 18:5: wait: Input should be a finite number (got inf)
# expect: 19:5: wait: Input should be less than or equal to 86400 (got '1000h')
# expect: 20:5: wait: Input should be less than or equal to 86400 (got '99999999999999999999999999h')
# expect: 21:45: wait_until.timeout: Input should be greater than 0 (got '0s')
# expect: 22:45: wait_until.timeout: Input should be a finite number (got nan)
# expect: 23:45: wait_until.threshold: Input should be a finite number (got nan)
# expect: 24:36: robot.times: Input should be less than or equal to 1000 (got 1000000000000000000000)
name: numbers out of range
encoder: openclip:ViT-B-32/openai
recognizers: {water_boiling: ../recognizer.yaml}
steps:
  - wait: -5
  - wait: -5s
  - wait: .nan
  - wait: .inf
  - wait: 1000h
  - wait: 99999999999999999999999999h
  - wait_until: {recognizer: water_boiling, timeout: 0s}
  - wait_until: {recognizer: water_boiling, timeout: .nan}
  - wait_until: {recognizer: water_boiling, threshold: .nan}
  - robot: {do: stir, target: pan, times: 1000000000000000000000}
