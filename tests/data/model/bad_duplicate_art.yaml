# expect: 8:5: duplicate articulation [b, a]
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
  - {name: b, file: b.obj}
articulations:
  - [a, b]
  - [b, a]
