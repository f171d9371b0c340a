# expect: 3:5: neo_hookean
materials:
  - name: bone
    law: neo_hookean
    E: 7300
