# expect: 2:10: byte 0xe9 is not UTF-8
name: café au lait
steps:
  - wait: 1s
