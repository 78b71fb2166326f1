# expect: 3:3: tag '!!python/object/apply:os.system' is not allowed
name: code in a key
? !!python/object/apply:os.system ["touch cookbot-hostile-marker"]
: 1
steps:
  - wait: 1s
