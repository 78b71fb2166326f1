cookbot_prompts: 1
spec:
  object: water
  container: pot
  changed:
  - boiled
  - boiling
  unchanged:
  - unboiled
  - not boiling
  articles:
  - a
  - the
  - this
  - that
  - ''
  forms:
  - '{article} {state} {object}'
  - '{article} {state} {object} in the {container}'
  - '{article} {object} that is {state} in the {container}'
  max_prompts: 50
prompts:
- text: a boiled water
  polarity: 1
- text: the boiled water
  polarity: 1
- text: this boiled water
  polarity: 1
- text: boiled water
  polarity: 1
- text: a boiling water
  polarity: 1
- text: the boiling water
  polarity: 1
- text: this boiling water
  polarity: 1
- text: that boiling water
  polarity: 1
- text: a boiled water in the pot
  polarity: 1
- text: the boiled water in the pot
  polarity: 1
- text: this boiled water in the pot
  polarity: 1
- text: that boiled water in the pot
  polarity: 1
- text: boiled water in the pot
  polarity: 1
- text: the boiling water in the pot
  polarity: 1
- text: this boiling water in the pot
  polarity: 1
- text: that boiling water in the pot
  polarity: 1
- text: boiling water in the pot
  polarity: 1
- text: the water that is boiled in the pot
  polarity: 1
- text: this water that is boiled in the pot
  polarity: 1
- text: that water that is boiled in the pot
  polarity: 1
- text: water that is boiled in the pot
  polarity: 1
- text: a water that is boiling in the pot
  polarity: 1
- text: this water that is boiling in the pot
  polarity: 1
- text: that water that is boiling in the pot
  polarity: 1
- text: water that is boiling in the pot
  polarity: 1
- text: an unboiled water
  polarity: -1
- text: the unboiled water
  polarity: -1
- text: this unboiled water
  polarity: -1
- text: unboiled water
  polarity: -1
- text: a not boiling water
  polarity: -1
- text: the not boiling water
  polarity: -1
- text: this not boiling water
  polarity: -1
- text: that not boiling water
  polarity: -1
- text: an unboiled water in the pot
  polarity: -1
- text: the unboiled water in the pot
  polarity: -1
- text: this unboiled water in the pot
  polarity: -1
- text: that unboiled water in the pot
  polarity: -1
- text: unboiled water in the pot
  polarity: -1
- text: the not boiling water in the pot
  polarity: -1
- text: this not boiling water in the pot
  polarity: -1
- text: that not boiling water in the pot
  polarity: -1
- text: not boiling water in the pot
  polarity: -1
- text: the water that is unboiled in the pot
  polarity: -1
- text: this water that is unboiled in the pot
  polarity: -1
- text: that water that is unboiled in the pot
  polarity: -1
- text: water that is unboiled in the pot
  polarity: -1
- text: a water that is not boiling in the pot
  polarity: -1
- text: this water that is not boiling in the pot
  polarity: -1
- text: that water that is not boiling in the pot
  polarity: -1
- text: water that is not boiling in the pot
  polarity: -1
