# expect: 7:1: expected a key name in the case file, found one with a NUL character (\0) in it
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
"ground\0": {friction: 0.6}
loads:
  - {load: AJL, force: 2100, region: AJL, direction: tibial_axis}
