# expect: 9:37: load 'AJL': unknown region 'tibia' (the regions of
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: tibia, direction: tibial_axis}
