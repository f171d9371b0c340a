# expect: 4:12: expected the bone name, found a value with a NUL character (\0) in it
format: footfe-foot-1
bones:
  - {name: "a\0b", file: a.obj}
articulations: []
