# expect: 10:26: tol_force_path must be in (0, 1], found 2
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
solver: {tol_force_path: 2}
