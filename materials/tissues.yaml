# footfe tissue set of seed 001 (Gefen et al., the FE foot model), from spec/tissues.csv.
# Units: mm, N, MPa (N/mm^2); nu, b and scale are dimensionless; the ligament_cubic
# coefficients a, b, c, e are in kN per (percent elongation)^3, ^2, ^1, ^0.
# Each entry: name, law (a registered material law, see docs/materials.md) and the law's
# parameters by the names its create function accepts (case-insensitive); rod laws add
# scale, the factor on the law's force (model.h: ff_material.rod_scale, default 1).
# A rod law's force is that of a whole ligament bundle; the rod element multiplies it by the
# rod's share of its bundle (1/n for n rods) and by scale.
materials:
  # Bone: E = 7300 MPa, nu = 0.3, linear elastic under large deformations: neo-Hookean
  # reducing to Hooke's law at small strain.
  - name: bone
    law: neo_hookean
    E: 7300
    nu: 0.3
  # Articular cartilage: E = 1 MPa, nu = 0.1.
  - name: cartilage
    law: neo_hookean
    E: 1
    nu: 0.1
  # Plantar fat pad: uniaxial compression, nominal stress a (exp(b eps) - 1) against engineering
  # strain (seed: sigma = a exp(b eps), R^2 = 0.99, Nakamura's heel pad), nu = 0.49.
  - name: fat_pad
    law: fat_pad
    a: 0.006
    b: 10.1
    nu: 0.49
  # Ligaments (Race and Amis): P[kN] = a d^3 + b d^2 + c d (+ e, dropped), d = elongation in %,
  # tension only, R^2 = 0.995. Bundle force; held at the cubic's peak (d = 0.904 %) beyond it.
  - name: ligament
    law: ligament_cubic
    a: -4.09
    b: 5.388
    c: 0.287
    e: 0.0017
    scale: 1.0
  # Plantar fascia (aponeurosis): 70 % of the ligament load at the same elongation.
  - name: plantar_fascia
    law: ligament_cubic
    a: -4.09
    b: 5.388
    c: 0.287
    e: 0.0017
    scale: 0.70
