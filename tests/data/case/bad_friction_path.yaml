# expect: 7:40: expected the friction path: ramp (friction along the load ramp) or release
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6, friction_path: sticky}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
