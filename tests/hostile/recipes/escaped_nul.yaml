# expect: 5:8: character U+0000 is not allowed (a control character, written as an escape)
name: escaped nul
encoder: openclip:ViT-B-32/openai
recognizers:
  egg: "/tmp/a\0b.yaml"
steps:
  - wait: 1s
