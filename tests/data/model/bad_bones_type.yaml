# expect: 3:8: expected 'bones' as a list of {name, file, scale, transform}, found a map
format: footfe-foot-1
bones: {name: a, file: a.obj}
articulations: []
