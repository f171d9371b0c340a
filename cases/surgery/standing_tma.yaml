# footfe case: virtual surgery on the standing case (cases/standing.yaml): transmetatarsal amputation.
# The standing case's keys unchanged, and a 'surgery:' list applied to the model before meshing
# (docs/surgery.md). Run all four with the intact foot and rank them:
#   footfe sweep cases/standing.yaml cases/surgery/*.yaml -o out/surgery --h 4
# Units mm, N, MPa, s, deg; planes and points in the model file's frame.
format: footfe-case-1
units: {length: mm, force: N, stress: MPa, time: s, angle: deg}
name: standing_tma
description: "transmetatarsal amputation: the forefoot removed by an oblique cut through the metatarsal shafts (the toes and the metatarsal heads go, the soft tissue closes flat on the stump)"
model: ../../meshes/foot.yaml
mesh: {h: 2.0}
body_weight: 600
position:
  inclination_deg: 0
  toes: aligned_with_metatarsals
  source: "the default foot's midstance posture (meshes/foot.yaml)"
ground: {friction: 0.6, friction_start: stick, elastic_slip: 0.1, source: "barefoot skin on a floor: static friction about 0.4-0.7 (docs/cases.md)"}
ankle: {hold: [rotation, horizontal]}   # the shank holds the talus: docs/cases.md
loads:
  - {load: AJL, force: 600, region: AJL, direction: [0, 0, -1], split: area, source: "body weight on the tibial plafond"}
solver: {method: bfgs, tol_force: 1.0e-6, dt0: 0.005, dtmax: 0.1, max_increments: 400}
surgery:
  - {cut: {point: [150, 0, 0], normal: [0.94, -0.34, 0]}, note: "20 deg oblique, parallel to the metatarsal parabola: mid-shaft of the first, distal third of the fifth"}
