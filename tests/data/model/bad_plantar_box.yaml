# expect: 7:21: expected 'x' as [x0, x1] with x0 < x1
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
plantar_regions:
  - {name: heel, x: [40, 10], y: [0, 1]}
