# expect: 7:9: unknown bone 'tibia'
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
  - {name: b, file: b.obj}
articulations:
  - [a, tibia]
