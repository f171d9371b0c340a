# expect: 7:20: the ankle angle (deg, + dorsiflexion) must be in [-60, 60], found 75
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
shank: {ankle_deg: 75}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
