# expect: 8:7: a 'thickness' goes with aspect plantar_layer, and only there
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
fat_pad:
  covers:
    - {bone: a, aspect: plantar_layer}
