# expect: 4:3: graph parameter name 'my-sigma' must be an identifier
graph: params
params:
  my-sigma: 2
nodes:
  read: {type: image.Read, params: {path: x.png}}
