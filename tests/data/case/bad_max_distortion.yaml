# expect: 10:26: max_distortion (0: off) must be in [0, 1], found -0.1
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
solver: {max_distortion: -0.1}
