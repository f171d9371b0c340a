# expect: 4:21: expected the bone's file name or a list of them, found an empty list
format: footfe-foot-1
bones:
  - {name: a, file: []}
articulations: []
