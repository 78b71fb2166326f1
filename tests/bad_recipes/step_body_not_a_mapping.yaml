# expect: 5:5: stove: Input should be a mapping of its fields
# expect: 6:5: robot: Input should be a mapping of its fields (got 5)
name: a step whose body is no mapping (the message named pydantic's class, 'instance of StoveCommand')
steps:
  - stove: null
  - robot: 5
