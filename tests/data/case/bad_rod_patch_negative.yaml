# expect: 5:25: the rod ends' patch radius (mm, 0: none) must be in [0, 20], found -1
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
mesh: {h: 2, rod_patch: -1}
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
