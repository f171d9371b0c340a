# a small valid model: relative file names resolve against this directory
format: footfe-foot-1
units: {length: mm, force: N, stress: MPa, time: s}
bones:
  - {name: a, file: sub/a.obj, scale: 1000, transform: [[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 0]]}
  - {name: b, file: [/abs/b.stl, b_distal.stl]}
articulations:
  - [a, b]
fat_pad:
  covers:
    - {bone: a, aspect: plantar_head}
  x_range: [-1, 10]
ligaments:
  - name: l1
    from: {bone: a, at: [0, 0, 0], radius: 3}
    to:
      - {bone: b, at: [1, 0, 0], radius: 3}
      - {bone: a, at: [2, 0, 0], radius: 2, weight: 3}
    rods: 4
    law: plantar_fascia
    fascia: true
regions:
  R1:
    - {bone: b, at: [1, 2, 3], radius: 4.5, weight: 0.25}
    - {bone: a, at: [1, 2, 3], radius: 4.5, weight: 0.75}
plantar_regions:
  - {name: heel, x: [0, 10], y: [-5, 5]}
positioning:
  mtp:
    - {toe: b, point: [0, 0, 0], axis: [0, 2, 0]}
  ankle: {point: [1, 2, 3], axis: [0, 1, 0]}
materials: {cartilage: soft_cartilage}
landmarks:
  hallux: b
  metatarsals: [a, b, a, b, a]
