# expect: 9:24: expected the force (N) (a number), found 'lots'
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: lots, region: AJL, direction: tibial_axis}
