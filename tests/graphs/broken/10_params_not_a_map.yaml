# expect: 6:13: 'params' must be a map
graph: params
nodes:
  read:
    type: image.Read
    params: [x.png]
