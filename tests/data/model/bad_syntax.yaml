# expect: 5:14: YAML syntax error: did not find expected
format: footfe-foot-1
bones:
  - {name: a, file: a.obj
articulations: []
