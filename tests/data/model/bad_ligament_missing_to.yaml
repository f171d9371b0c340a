# expect: 8:5: missing key 'to' in a ligament
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
  - {name: b, file: b.obj}
articulations: []
ligaments:
  - name: l1
    from: {bone: a, at: [0, 0, 0], radius: 3}
    rods: 2
