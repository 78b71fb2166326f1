# expect: 3:1: unknown encoder 'clip-ish'
name: an encoder cookbot does not know
encoder: clip-ish
steps:
  - wait: 1s
