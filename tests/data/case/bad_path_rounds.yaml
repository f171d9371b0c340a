# expect: 10:23: expected path_rounds (0: every round the contact asks for) (an integer >= 0), found '-1'
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
solver: {path_rounds: -1}
