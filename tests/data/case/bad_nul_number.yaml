# expect: 9:24: expected the force (N), found a value with a NUL character (\0) in it
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: "2100\0junk", region: AJL, direction: tibial_axis}
