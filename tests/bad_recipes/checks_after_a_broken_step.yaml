# expect: 14:5: wait: bad duration '3 minutes'
# expect: 15:18: unknown recognizer 'nope' (declare it under 'recognizers')
# expect: 17:9: wait: bad duration 'soon'
# expect: 18:22: unknown recognizer 'nada' (declare it under 'recognizers')
# expect: 21:11: unknown step kind 'fry'
# expect: 22:11: arm 'right' is also used by branch 1 of this parallel block; parallel branches may not share an arm
# expect: 24:9: wait: bad duration 'x'
# expect: 25:22: unknown recognizer 'zilch' (declare it under 'recognizers')
name: checks after a broken step
encoder: openclip:ViT-B-32/openai
recognizers: {water_boiling: ok.yaml}
steps:
  # each later check still finds the lines of the steps after a broken one
  - wait: 3 minutes
  - wait_until: {recognizer: nope}
  - sequence:
      - wait: soon
      - wait_until: {recognizer: nada}
  - parallel:
      - - robot: {do: stir, target: pan, times: 3}
      - - fry: {}
        - robot: {do: pick, object: spatula}
    on_failure:
      - wait: x
      - wait_until: {recognizer: zilch}
