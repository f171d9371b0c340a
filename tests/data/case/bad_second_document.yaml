# expect: 10:1: a second YAML document (the file must hold one)
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 2100, region: AJL, direction: tibial_axis}
---
format: footfe-case-1
name: u
