# expect: 10:28: dtmin 0.1 is larger than dt0 0.01
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
solver: {dt0: 0.01, dtmin: 0.1}
