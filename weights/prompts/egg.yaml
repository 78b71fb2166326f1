cookbot_prompts: 1
spec:
  object: egg
  container: pan
  changed:
  - fried
  - cooked
  unchanged:
  - raw
  - uncooked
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
- text: a fried egg
  polarity: 1
- text: the fried egg
  polarity: 1
- text: this fried egg
  polarity: 1
- text: fried egg
  polarity: 1
- text: a cooked egg
  polarity: 1
- text: the cooked egg
  polarity: 1
- text: this cooked egg
  polarity: 1
- text: that cooked egg
  polarity: 1
- text: a fried egg in the pan
  polarity: 1
- text: the fried egg in the pan
  polarity: 1
- text: this fried egg in the pan
  polarity: 1
- text: that fried egg in the pan
  polarity: 1
- text: fried egg in the pan
  polarity: 1
- text: the cooked egg in the pan
  polarity: 1
- text: this cooked egg in the pan
  polarity: 1
- text: that cooked egg in the pan
  polarity: 1
- text: cooked egg in the pan
  polarity: 1
- text: the egg that is fried in the pan
  polarity: 1
- text: this egg that is fried in the pan
  polarity: 1
- text: that egg that is fried in the pan
  polarity: 1
- text: egg that is fried in the pan
  polarity: 1
- text: an egg that is cooked in the pan
  polarity: 1
- text: this egg that is cooked in the pan
  polarity: 1
- text: that egg that is cooked in the pan
  polarity: 1
- text: egg that is cooked in the pan
  polarity: 1
- text: a raw egg
  polarity: -1
- text: the raw egg
  polarity: -1
- text: this raw egg
  polarity: -1
- text: raw egg
  polarity: -1
- text: an uncooked egg
  polarity: -1
- text: the uncooked egg
  polarity: -1
- text: this uncooked egg
  polarity: -1
- text: that uncooked egg
  polarity: -1
- text: a raw egg in the pan
  polarity: -1
- text: the raw egg in the pan
  polarity: -1
- text: this raw egg in the pan
  polarity: -1
- text: that raw egg in the pan
  polarity: -1
- text: raw egg in the pan
  polarity: -1
- text: the uncooked egg in the pan
  polarity: -1
- text: this uncooked egg in the pan
  polarity: -1
- text: that uncooked egg in the pan
  polarity: -1
- text: uncooked egg in the pan
  polarity: -1
- text: the egg that is raw in the pan
  polarity: -1
- text: this egg that is raw in the pan
  polarity: -1
- text: that egg that is raw in the pan
  polarity: -1
- text: egg that is raw in the pan
  polarity: -1
- text: an egg that is uncooked in the pan
  polarity: -1
- text: this egg that is uncooked in the pan
  polarity: -1
- text: that egg that is uncooked in the pan
  polarity: -1
- text: egg that is uncooked in the pan
  polarity: -1
