# expect: 7:1: unknown key 'bonez' in the foot model file
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations:
  - []
bonez: []
