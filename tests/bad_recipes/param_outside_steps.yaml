# expect: 7:1: '$title': parameters are used in steps only
# expect: 12:9: '$item': parameters are used in steps only
# expect: 14:15: '$water': parameters are used in steps only
# expect: 16:13: '${burner}' is no parameter reference: write $name
# expect: 17:23: '$pose ' is no parameter reference: write $name
name: references a recipe takes as written (--set changed nothing), and ones that are no references
description: $title
params:
  title: {type: string, default: Broccoli}
  item: {type: string, default: pot}
  burner: {type: string, default: front_left}
needs: [$item]
encoder: openclip:ViT-B-32/openai
recognizers: {$water: ok.yaml}
steps:
  - stove: {burner: "${burner}", power: high}
  - robot: {do: move, pose: "$pose "}
  - confirm: "$5 tip? (text: a confirm's message)"
