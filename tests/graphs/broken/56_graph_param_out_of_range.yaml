# expect: 4:10: graph parameter 'sigma': the number 1e999 is out of range
graph: params
params:
  sigma: 1e999
nodes:
  read: {type: image.Read, params: {path: x.png}}
