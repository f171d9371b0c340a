# expect: 2:9: unknown format 'footfe-foot-7' (expected footfe-foot-1)
format: footfe-foot-7
bones:
  - {name: a, file: a.obj}
articulations: []
