# expect: 8:10: unknown law 'mooney' (expected a registered solid or rod law
materials:
  - name: bone
    law: neo_hookean
    E: 7300
    nu: 0.3
  - name: cartilage
    law: mooney
    E: 1
