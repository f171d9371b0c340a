# expect: 7:39: the first contact's reach touch_within (mm) must be in [0, 5], found -0.5
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6, touch_within: -0.5}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
