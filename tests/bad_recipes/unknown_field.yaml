# expect: 4:36: unknown field 'speed'
name: unknown field
steps:
  - robot: {do: stir, target: pan, speed: fast}
