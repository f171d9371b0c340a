# expect: 8:40: expected a positive 'radius', found -2
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
regions:
  TS:
    - {bone: a, at: [0, 0, 0], radius: -2, weight: 1}
