# expect: 4:11: '010' is not allowed: YAML 1.1 reads it as 8 (octal), YAML 1.2 as 10; write 10 or 8, without the leading zero
name: an octal wait (8 s to YAML 1.1, 10 s to YAML 1.2)
steps:
  - wait: 010
