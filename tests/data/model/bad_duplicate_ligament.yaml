# expect: 13:11: duplicate ligament name 'l1'
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
  - {name: b, file: b.obj}
articulations: []
ligaments:
  - name: l1
    from: {bone: a, at: [0, 0, 0], radius: 3}
    to: {bone: b, at: [1, 0, 0], radius: 3}
    rods: 2
    law: ligament
  - name: l1
    from: {bone: a, at: [0, 0, 0], radius: 3}
    to: {bone: b, at: [1, 0, 0], radius: 3}
    rods: 2
