# footfe case: virtual surgery on the midstance subphase (cases/midstance.yaml): partial (medial band) plantar fasciotomy: the medial component to the hallux released.
# The midstance case's keys unchanged (seed 001 Table 1 and 2), and a 'surgery:' list applied to
# the model before meshing (docs/surgery.md). Run all four with the intact foot and rank them:
#   footfe sweep cases/midstance.yaml cases/surgery/midstance_*.yaml -o out/surgery_midstance --h 4
# Units mm, N, MPa, s, deg; planes and points in the model file's frame.
format: footfe-case-1
units: {length: mm, force: N, stress: MPa, time: s, angle: deg}
name: midstance_fasciotomy_medial
description: "midstance: partial (medial band) plantar fasciotomy: the medial component to the hallux released"
model: ../../meshes/foot.yaml
tendons: ../../meshes/tendons.yaml
tissues: ../../materials/tissues_gait.yaml   # seed 001's, cartilage at 10 MPa (its short-time modulus): see that file
mesh: {h: 2.0}
body_weight: 600          # seed 001: loads for a body weight of 600 N
timing: {stance_s: [0.2, 0.4], stance_pct: 52.17, source: "seed 001 Table 1 (0.5-0.9 m/s); share of a 0.575 s stance (Table 1 toe-off mid-range), meshes/tendons.yaml"}
position:
  inclination_deg: 0     # seed 001 Table 1 mid-range; + heel down / toes up, 0 foot flat
  pivot: heel
  toes: aligned_with_metatarsals
  source: "seed 001 Table 1: inclination 0 to 0 deg, toes aligned_with_metatarsals"
shank:
  ankle_deg: 9.16           # + dorsiflexion: the shank turned forward over the foot
  source: "OpenSim gait2392 subject01 walk1 inverse kinematics at 52.17 % of stance (meshes/tendons.yaml)"
ground: {friction: 0.6, friction_start: stick, elastic_slip: 0.1, source: "barefoot skin on a floor: static friction about 0.4-0.7 (docs/cases.md)"}
ankle: {hold: [rotation, horizontal]}   # the shank holds the talus: docs/cases.md
loads:                     # seed 001 Table 2 [N]; directions and splits: docs/cases.md
  - {load: TS, force: 550, region: TS, direction: tendon, split: {parts: 10}, source: "seed 001 Table 2"}
  - {load: TP, force: 110, region: TP, direction: tendon, split: {parts: 5}, source: "seed 001 Table 2"}
  - {load: FHL, force: 923, region: FHL, direction: tendon, split: {parts: 10}, source: "seed 001 Table 2"}
  - {load: FDL, force: 16, region: FDL, direction: tendon, split: {parts: 4}, source: "seed 001 Table 2"}
  - {load: PL, force: 1164, region: PL, direction: tendon, split: {parts: 10}, source: "seed 001 Table 2"}
  - {load: PB, force: 66, region: PB, direction: tendon, split: {parts: 4}, source: "seed 001 Table 2"}
  - {load: AJL, force: 2100, region: AJL, direction: tibial_axis, split: area, source: "seed 001 Table 2"}
  - {load: MED_PULLEY, force: 645, region: medial_pulley, direction: pulley, split: nodes, source: "seed 001 Table 2"}
  - {load: LAT_PULLEY, force: 256, region: lateral_pulley, direction: pulley, split: nodes, source: "seed 001 Table 2"}
solver: {method: bfgs, tol_force: 1.0e-6, dt0: 0.01, dtmax: 0.1, max_increments: 400}
subphase: midstance
surgery:
  - {remove_ligament: plantar_aponeurosis_1, note: "the medial band, as in an endoscopic partial release"}
