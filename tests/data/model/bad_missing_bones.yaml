# expect: 2:1: missing key 'bones' in the foot model file
format: footfe-foot-1
articulations: []
