# expect: 4:20: the timing must be [t0, t1] with 0 <= t0 <= t1, found [0.4, 0.2]
format: footfe-case-1
name: t
timing: {stance_s: [0.4, 0.2]}
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
