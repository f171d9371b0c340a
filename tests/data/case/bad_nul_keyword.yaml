# expect: 6:39: expected the pivot: heel, forefoot or ankle
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
tendons: ../../../meshes/tendons.yaml
position: {inclination_deg: 0, pivot: "heel\0"}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 2100, region: AJL, direction: tibial_axis}
