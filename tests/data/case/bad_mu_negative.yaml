# expect: 7:20: the friction coefficient must be in [0, 10], found -0.1
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: -0.1}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
