# expect: 10:12: duplicate load 'AJL'
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
  - {load: AJL, force: 10, region: AJL, direction: [0, 0, -1]}
