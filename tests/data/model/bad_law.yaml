# expect: 12:10: unknown law 'spring' (expected ligament or plantar_fascia)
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
    law: spring
