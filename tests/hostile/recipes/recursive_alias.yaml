# expect: 3:8: anchors and aliases (&name, *name) are not allowed
name: cycle
steps: &a
  - sequence: *a
