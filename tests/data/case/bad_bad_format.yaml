# expect: 2:9: unknown format 'footfe-case-9' (expected footfe-case-1)
format: footfe-case-9
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
