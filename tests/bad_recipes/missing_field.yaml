# expect: 4:5: robot: 'place' needs field 'into'
name: missing field
steps:
  - robot: {do: place, object: broccoli_sieve}
