# footfe case: the heel strike subphase of stance (seed 001, Gefen et al. 2000).
# Written by tools/make_cases.py from seed 001 Table 1 (position) and Table 2 (loads) and the ankle
# angles of meshes/tendons.yaml; format and meaning of every key: docs/cases.md. Units mm, N, MPa, s, deg.
format: footfe-case-1
units: {length: mm, force: N, stress: MPa, time: s, angle: deg}
name: heel_strike
description: "seed 001 heel strike: Table 1 inclination 8 to 11 deg (mid-range used), Table 2 loads"
model: ../meshes/foot.yaml
tendons: ../meshes/tendons.yaml
tissues: ../materials/tissues_gait.yaml   # seed 001's, cartilage at 10 MPa (its short-time modulus): see that file
mesh: {h: 2.0}
body_weight: 600          # seed 001: loads for a body weight of 600 N
timing: {stance_s: [0.02, 0.1], stance_pct: 10.43, source: "seed 001 Table 1 (0.5-0.9 m/s); share of a 0.575 s stance (Table 1 toe-off mid-range), meshes/tendons.yaml"}
position:
  inclination_deg: 9.5     # seed 001 Table 1 mid-range; + heel down / toes up, 0 foot flat
  pivot: heel
  toes: aligned_with_metatarsals
  source: "seed 001 Table 1: inclination 8 to 11 deg, toes aligned_with_metatarsals"
shank:
  ankle_deg: -1.01           # + dorsiflexion: the shank turned forward over the foot
  source: "OpenSim gait2392 subject01 walk1 inverse kinematics at 10.43 % of stance (meshes/tendons.yaml)"
ground: {friction: 0.6, friction_start: stick, elastic_slip: 0.1, source: "barefoot skin on a floor: static friction about 0.4-0.7 (docs/cases.md)"}
ankle: {hold: [rotation, horizontal]}   # the shank holds the talus: docs/cases.md
loads:                     # seed 001 Table 2 [N]; directions and splits: docs/cases.md
  - {load: TA, force: 535, region: TA, direction: tendon, split: {parts: 10}, source: "seed 001 Table 2"}
  - {load: EHL, force: 424, region: EHL, direction: tendon, split: {parts: 5}, source: "seed 001 Table 2"}
  - {load: EDL, force: 372, region: EDL, direction: tendon, split: {parts: 5}, source: "seed 001 Table 2"}
  - {load: PT, force: 17, region: PT, direction: tendon, split: {parts: 4}, source: "seed 001 Table 2"}
  - {load: TP, force: 94, region: TP, direction: tendon, split: {parts: 4}, source: "seed 001 Table 2"}
  - {load: AJL, force: 1350, region: AJL, direction: tibial_axis, split: area, source: "seed 001 Table 2"}
  - {load: LAT_PULLEY, force: 716, region: lateral_pulley, direction: pulley, split: nodes, source: "seed 001 Table 2"}
solver: {method: bfgs, tol_force: 1.0e-6, dt0: 0.01, dtmax: 0.1, max_increments: 400}
