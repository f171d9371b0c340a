# expect: 7:26: expected what the ankle holds: rotation, horizontal, vertical, a list of them or none
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ankle: {hold: [rotation, upright]}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
