# expect: 3:8: tag '!!python/object/apply:os.system' is not allowed
name: code in yaml
steps: !!python/object/apply:os.system ["echo hacked"]
