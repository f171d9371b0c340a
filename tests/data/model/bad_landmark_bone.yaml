# expect: 7:11: unknown bone 'toe_1' (expected a name from 'bones:')
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
landmarks:
  hallux: toe_1
