cookbot_prompts: 1
spec:
  object: onion
  container: pan
  changed:
  - cooked
  - fried
  unchanged:
  - raw
  - not cooked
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
- text: a cooked onion
  polarity: 1
- text: the cooked onion
  polarity: 1
- text: this cooked onion
  polarity: 1
- text: cooked onion
  polarity: 1
- text: a fried onion
  polarity: 1
- text: the fried onion
  polarity: 1
- text: this fried onion
  polarity: 1
- text: that fried onion
  polarity: 1
- text: a cooked onion in the pan
  polarity: 1
- text: the cooked onion in the pan
  polarity: 1
- text: this cooked onion in the pan
  polarity: 1
- text: that cooked onion in the pan
  polarity: 1
- text: cooked onion in the pan
  polarity: 1
- text: the fried onion in the pan
  polarity: 1
- text: this fried onion in the pan
  polarity: 1
- text: that fried onion in the pan
  polarity: 1
- text: fried onion in the pan
  polarity: 1
- text: the onion that is cooked in the pan
  polarity: 1
- text: this onion that is cooked in the pan
  polarity: 1
- text: that onion that is cooked in the pan
  polarity: 1
- text: onion that is cooked in the pan
  polarity: 1
- text: an onion that is fried in the pan
  polarity: 1
- text: this onion that is fried in the pan
  polarity: 1
- text: that onion that is fried in the pan
  polarity: 1
- text: onion that is fried in the pan
  polarity: 1
- text: a raw onion
  polarity: -1
- text: the raw onion
  polarity: -1
- text: this raw onion
  polarity: -1
- text: raw onion
  polarity: -1
- text: a not cooked onion
  polarity: -1
- text: the not cooked onion
  polarity: -1
- text: this not cooked onion
  polarity: -1
- text: that not cooked onion
  polarity: -1
- text: a raw onion in the pan
  polarity: -1
- text: the raw onion in the pan
  polarity: -1
- text: this raw onion in the pan
  polarity: -1
- text: that raw onion in the pan
  polarity: -1
- text: raw onion in the pan
  polarity: -1
- text: the not cooked onion in the pan
  polarity: -1
- text: this not cooked onion in the pan
  polarity: -1
- text: that not cooked onion in the pan
  polarity: -1
- text: not cooked onion in the pan
  polarity: -1
- text: the onion that is raw in the pan
  polarity: -1
- text: this onion that is raw in the pan
  polarity: -1
- text: that onion that is raw in the pan
  polarity: -1
- text: onion that is raw in the pan
  polarity: -1
- text: an onion that is not cooked in the pan
  polarity: -1
- text: this onion that is not cooked in the pan
  polarity: -1
- text: that onion that is not cooked in the pan
  polarity: -1
- text: onion that is not cooked in the pan
  polarity: -1
