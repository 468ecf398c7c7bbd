# args: --set sigma
# expect: 5:3: --set 'sigma': expected NAME=VALUE or NODE.PARAM=VALUE
graph: set
params:
  sigma: 2.0
nodes:
  read: {type: image.Read, params: {path: x.png}}
