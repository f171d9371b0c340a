# footfe case: the toe off subphase of stance (seed 001, Gefen et al. 2000).
# Written by tools/make_cases.py from seed 001 Table 1 (position) and Table 2 (loads) and the ankle
# angles of meshes/tendons.yaml; format and meaning of every key: docs/cases.md. Units mm, N, MPa, s, deg.
# Calibration: Table 2's toe-off loads pull the foot off the ground (their sum points up by ~440 N, docs/loads.md): muscles at the seed's lower bound (x 0.70) and the ankle load at its upper bound (x 1.25), the only corner of the seed's ranges where the ground can carry them.
format: footfe-case-1
units: {length: mm, force: N, stress: MPa, time: s, angle: deg}
name: toe_off
description: "seed 001 toe off: Table 1 inclination -21 to -15 deg (mid-range used), Table 2 loads"
model: ../meshes/foot.yaml
tendons: ../meshes/tendons.yaml
mesh: {h: 2.0}
body_weight: 600          # seed 001: loads for a body weight of 600 N
timing: {stance_s: [0.4, 0.75], stance_pct: 100, source: "seed 001 Table 1 (0.5-0.9 m/s); share of a 0.575 s stance (Table 1 toe-off mid-range), meshes/tendons.yaml"}
position:
  inclination_deg: -18     # seed 001 Table 1 mid-range; + heel down / toes up, 0 foot flat
  pivot: forefoot
  toes: flat_on_ground
  source: "seed 001 Table 1: inclination -21 to -15 deg, toes flat_on_ground"
shank:
  ankle_deg: -1.92           # + dorsiflexion: the shank turned forward over the foot
  source: "OpenSim gait2392 subject01 walk1 inverse kinematics at 100 % of stance (meshes/tendons.yaml)"
ground: {friction: 0.6, source: "barefoot skin on a floor: static friction about 0.4-0.7 (docs/cases.md)"}
ankle: {hold: [rotation, horizontal]}   # the shank holds the talus: docs/cases.md
loads:                     # seed 001 Table 2 [N]; directions and splits: docs/cases.md
  - {load: TA, force: 186.9, region: TA, direction: tendon, split: {parts: 5}, source: "seed 001 Table 2 267 N x 0.7 (calibration, see the file header)"}
  - {load: EHL, force: 148.4, region: EHL, direction: tendon, split: {parts: 5}, source: "seed 001 Table 2 212 N x 0.7 (calibration, see the file header)"}
  - {load: EDL, force: 130.2, region: EDL, direction: tendon, split: {parts: 5}, source: "seed 001 Table 2 186 N x 0.7 (calibration, see the file header)"}
  - {load: PT, force: 6.3, region: PT, direction: tendon, split: {parts: 4}, source: "seed 001 Table 2 9 N x 0.7 (calibration, see the file header)"}
  - {load: TS, force: 210, region: TS, direction: tendon, split: {parts: 5}, source: "seed 001 Table 2 300 N x 0.7 (calibration, see the file header)"}
  - {load: TP, force: 155.4, region: TP, direction: tendon, split: {parts: 5}, source: "seed 001 Table 2 222 N x 0.7 (calibration, see the file header)"}
  - {load: AH, force: 18.9, region: AH_origin, to: AH_insertion, direction: pair, split: {parts: 4}, source: "seed 001 Table 2 27 N x 0.7 (calibration, see the file header)"}
  - {load: AJL, force: 375, region: AJL, direction: tibial_axis, split: area, source: "seed 001 Table 2 300 N x 1.25 (calibration, see the file header)"}
solver: {method: bfgs, tol_force: 1.0e-6, dt0: 0.01, dtmax: 0.1, max_increments: 400}
