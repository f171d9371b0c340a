# expect: 7:9: missing key 'friction' in the ground
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {kappa: 10}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
