# expect: 2:7: character U+001B is not allowed (a control character, written as an escape)
name: "\e[2J\e[Hcleared"
steps:
  - wait: 1s
