# expect: 7:39: the friction tolerance (share of the normal force) must be in (0, 0.5], found 0.9
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6, friction_tol: 0.9}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
