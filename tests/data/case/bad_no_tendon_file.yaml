# expect: 8:5: load 'AJL': its direction needs a tendon file ('tendons:' in the case)
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
