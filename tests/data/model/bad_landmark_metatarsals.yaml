# expect: 7:16: expected 'metatarsals' as a list of the 5 metatarsals, 1st to 5th, found 4 items
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
landmarks:
  metatarsals: [a, a, a, a]
