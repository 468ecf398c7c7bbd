# expect: 2:8: 'graph' (the graph's name) must be a scalar, not a map
graph: {name: demo}
nodes:
  read: {type: image.Read, params: {path: x.png}}
