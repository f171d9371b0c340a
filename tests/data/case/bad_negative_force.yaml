# expect: 9:24: the force (N) must be > 0, found -600
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: -600, region: AJL, direction: tibial_axis}
