# expect: 8:51: expected a 'thickness' > 0, found -2
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
fat_pad:
  covers:
    - {bone: a, aspect: plantar_layer, thickness: -2}
