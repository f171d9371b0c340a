# expect: 7:11: duplicate material name 'bone'
materials:
  - name: bone
    law: neo_hookean
    E: 7300
    nu: 0.3
  - name: bone
    law: neo_hookean
    E: 7300
    nu: 0.3
