# expect: 5:8: expected E (a number), found 'stiff'
materials:
  - name: bone
    law: neo_hookean
    E: stiff
    nu: 0.3
