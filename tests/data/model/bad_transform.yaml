# expect: 4:39: expected 'transform' as 3 rows of 4 numbers, found 2 rows
format: footfe-foot-1
bones:
  - {name: a, file: a.obj, transform: [[1, 0, 0, 0], [0, 1, 0, 0]]}
articulations: []
