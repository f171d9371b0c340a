# expect: 3:17: unsupported length unit 'm' (expected mm)
format: footfe-foot-1
units: {length: m}
bones:
  - {name: a, file: a.obj}
articulations: []
