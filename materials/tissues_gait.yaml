# footfe tissue set for the stance subphases (cases/<subphase>.yaml): seed 001's (tissues.yaml) with
# articular cartilage at its short-time modulus. Units: mm, N, MPa (N/mm^2); nu, b and scale are
# dimensionless; the ligament_cubic coefficients a, b, c, e are in kN per (percent elongation)^3,
# ^2, ^1, ^0. Each entry: name, law (docs/materials.md) and the law's parameters.
#
# Why cartilage differs from seed 001's 1 MPa (docs/cases.md, "Cartilage under gait loads"):
# 1 MPa is cartilage's equilibrium (long-time) modulus; under the loading of a stance phase,
# a few tenths of a second, the interstitial fluid has no time to flow and the tissue answers
# about ten times stiffer (its instantaneous modulus, of the order of 10 MPa). Seed 001 states
# its tissues as linear elastic "under quasi-impact loading", and its Table 2 loads carry ~1 kN
# through single joints: with E = 1 MPa footfe's large-deformation solve crushes the first ray's
# cartilage by up to 93 % at midstance and does not converge; with 10 MPa midstance converges at
# h = 4 (measured, docs/cases.md, "Where the subphases stand"). The other tissues are seed 001's.
materials:
  - name: bone
    law: neo_hookean
    E: 7300
    nu: 0.3
  - name: cartilage
    law: neo_hookean
    E: 10
    nu: 0.1
  - name: fat_pad
    law: fat_pad
    a: 0.006
    b: 10.1
    nu: 0.49
  - name: ligament
    law: ligament_cubic
    a: -4.09
    b: 5.388
    c: 0.287
    e: 0.0017
    scale: 1.0
  - name: plantar_fascia
    law: ligament_cubic
    a: -4.09
    b: 5.388
    c: 0.287
    e: 0.0017
    scale: 0.70
