# expect: 8:25: unknown aspect 'dorsal' (expected plantar, plantar_head or plantar_layer)
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
fat_pad:
  covers:
    - {bone: a, aspect: dorsal}
