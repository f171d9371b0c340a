# expect: 7:7: expected at least one part in the region
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
regions:
  TS: []
