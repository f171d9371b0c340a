# expect: 8:14: unknown bone 'fibula'
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
regions:
  TS:
    - {bone: fibula, at: [0, 0, 0], radius: 2}
