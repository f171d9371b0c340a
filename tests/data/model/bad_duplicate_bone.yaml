# expect: 5:12: duplicate bone name 'a'
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
  - {name: a, file: b.obj}
articulations: []
