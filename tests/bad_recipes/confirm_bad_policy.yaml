# expect: 4:63: confirm.on_timeout: Input should be 'abort' or 'continue' (got 'ask again')
name: confirm with a bad policy
steps:
  - confirm: {message: Put the egg in the pan, timeout: 2min, on_timeout: ask again}
