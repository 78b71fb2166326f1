# expect: 4:5: confirm.message: String should have at least 1 character (got '')
name: confirm nothing
steps:
  - confirm: ""
