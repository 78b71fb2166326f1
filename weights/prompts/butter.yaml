cookbot_prompts: 1
spec:
  object: butter
  container: pan
  changed:
  - melted
  unchanged:
  - not melted
  - solid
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
- text: a melted butter
  polarity: 1
- text: the melted butter
  polarity: 1
- text: this melted butter
  polarity: 1
- text: that melted butter
  polarity: 1
- text: melted butter
  polarity: 1
- text: a melted butter in the pan
  polarity: 1
- text: the melted butter in the pan
  polarity: 1
- text: this melted butter in the pan
  polarity: 1
- text: that melted butter in the pan
  polarity: 1
- text: melted butter in the pan
  polarity: 1
- text: a butter that is melted in the pan
  polarity: 1
- text: the butter that is melted in the pan
  polarity: 1
- text: this butter that is melted in the pan
  polarity: 1
- text: that butter that is melted in the pan
  polarity: 1
- text: butter that is melted in the pan
  polarity: 1
- text: a not melted butter
  polarity: -1
- text: the not melted butter
  polarity: -1
- text: this not melted butter
  polarity: -1
- text: that not melted butter
  polarity: -1
- text: not melted butter
  polarity: -1
- text: a solid butter
  polarity: -1
- text: the solid butter
  polarity: -1
- text: this solid butter
  polarity: -1
- text: that solid butter
  polarity: -1
- text: solid butter
  polarity: -1
- text: a not melted butter in the pan
  polarity: -1
- text: the not melted butter in the pan
  polarity: -1
- text: this not melted butter in the pan
  polarity: -1
- text: that not melted butter in the pan
  polarity: -1
- text: not melted butter in the pan
  polarity: -1
- text: a solid butter in the pan
  polarity: -1
- text: the solid butter in the pan
  polarity: -1
- text: this solid butter in the pan
  polarity: -1
- text: that solid butter in the pan
  polarity: -1
- text: solid butter in the pan
  polarity: -1
- text: a butter that is not melted in the pan
  polarity: -1
- text: the butter that is not melted in the pan
  polarity: -1
- text: this butter that is not melted in the pan
  polarity: -1
- text: that butter that is not melted in the pan
  polarity: -1
- text: butter that is not melted in the pan
  polarity: -1
- text: a butter that is solid in the pan
  polarity: -1
- text: the butter that is solid in the pan
  polarity: -1
- text: this butter that is solid in the pan
  polarity: -1
- text: that butter that is solid in the pan
  polarity: -1
- text: butter that is solid in the pan
  polarity: -1
