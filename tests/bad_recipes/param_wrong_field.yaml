# expect: 6:33: stove.power: Input should be 'off', 'low', 'medium' or 'high' (got $strokes, whose default is 8)
name: a parameter where its type does not go
params:
  strokes: {type: integer, default: 8}
steps:
  - stove: {burner: front_left, power: $strokes}
