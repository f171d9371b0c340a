# expect: 7:41: expected how each increment's friction starts: coulomb (Coulomb's bounds from its first round) or stick
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6, friction_start: slip}
loads:
  - {load: AJL, force: 600, region: AJL, direction: tibial_axis}
