# expect: 4:11: the mesh size h (mm) must be in [0.05, 50], found 0
format: footfe-case-1
name: t
mesh: {h: 0}
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
