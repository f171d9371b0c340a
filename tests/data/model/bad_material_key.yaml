# expect: 6:13: unknown key 'tendon' in 'materials' (expected one of: bone, cartilage, fat_pad, ligament, plantar_fascia)
format: footfe-foot-1
bones:
  - {name: a, file: a.obj}
articulations: []
materials: {tendon: ligament}
