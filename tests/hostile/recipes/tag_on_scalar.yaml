# expect: 4:11: tag '!!float' is not allowed
name: a harmless tag is refused too
steps:
  - wait: !!float 1
