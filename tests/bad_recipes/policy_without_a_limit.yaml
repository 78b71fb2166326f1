# expect: 7:5: wait_until: 'on_timeout' goes with 'timeout'
# expect: 8:5: confirm: 'on_timeout' goes with 'timeout'
# expect: 9:5: repeat: 'on_timeout' goes with 'timeout', or with 'max' and 'until'
# expect: 10:5: repeat: 'on_timeout' goes with 'timeout', or with 'max' and 'until'
name: a policy for a timeout that cannot happen (valid before, and the graph drew no timeout edge)
steps:
  - wait_until: {recognizer: w, on_timeout: continue}
  - confirm: {message: ready, on_timeout: continue}
  - repeat: {max: 3, on_timeout: continue, steps: [{wait: 1s}]}
  - repeat: {until: w, on_timeout: continue, steps: [{wait: 1s}]}
