# expect: 3:9: 'params' must be a map of name: value, not a list
graph: params
params: [sigma, 2]
nodes:
  read: {type: image.Read, params: {path: x.png}}
