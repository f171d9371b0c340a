# expect: 9:38: expected the region, found a value with a NUL character (\0) in it
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 2100, region: "AJL\0", direction: tibial_axis}
