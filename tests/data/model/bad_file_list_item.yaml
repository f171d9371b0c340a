# expect: 4:29: expected the bone's file name, found a map
format: footfe-foot-1
bones:
  - {name: a, file: [a.obj, {x: 1}]}
articulations: []
