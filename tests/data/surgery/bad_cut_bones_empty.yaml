# expect: 11:64: 'bones' lists no bone
format: footfe-case-1
name: t
model: ../../../meshes/foot.yaml
position: {inclination_deg: 0}
ground: {friction: 0.6}
loads:
  - {load: AJL, force: 600, region: AJL, direction: [0, 0, -1], split: area}
  - {load: FHL, force: 100, region: FHL, direction: [-1, 0, 0]}
surgery:
  - {cut: {point: [138, -36, 20], normal: [1, -0.2, 0], bones: []}}
