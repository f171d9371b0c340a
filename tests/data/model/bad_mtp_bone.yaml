# expect: 8:13: unknown bone 'toe_9'
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
positioning:
  mtp:
    - {toe: toe_9, point: [0, 0, 0], axis: [0, 1, 0]}
