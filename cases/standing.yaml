# footfe case: quiet standing on one foot under the body weight (the README's example before the
# stance subphases existed, as a case file). Format: docs/cases.md. Units mm, N, MPa, s, deg.
format: footfe-case-1
units: {length: mm, force: N, stress: MPa, time: s, angle: deg}
name: standing
description: "one-legged quiet standing: 600 N straight down on the talar dome, foot flat, no muscle force"
model: ../meshes/foot.yaml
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
