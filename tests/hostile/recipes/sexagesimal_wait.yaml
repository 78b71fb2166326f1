# expect: 4:11: '1:30' is not allowed: YAML 1.1 reads it as 90 (base 60), YAML 1.2 as text; write 90, or quote it for text
name: a base-60 wait (90 s to YAML 1.1, text to YAML 1.2)
steps:
  - wait: 1:30
