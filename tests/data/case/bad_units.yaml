# expect: 4:17: footfe reads cases in mm, N, MPa, s and deg only: length must be mm
format: footfe-case-1
name: t
units: {length: m}
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
