# expect: 3:8: not valid YAML: tag 'tag:yaml.org,2002:python/object/apply:os.system' is not allowed in a recipe
name: code in yaml
steps: !!python/object/apply:os.system ["echo hacked"]
