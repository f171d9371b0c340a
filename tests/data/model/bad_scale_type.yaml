# expect: 4:35: expected the bone's scale (a number), found 'big'
format: footfe-foot-1
bones:
  - {name: a, file: a.obj, scale: big}
articulations: []
