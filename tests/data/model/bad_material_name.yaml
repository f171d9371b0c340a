# expect: 7:14: expected a material name of the tissue set, found a list
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
materials:
  cartilage: [soft, hard]
