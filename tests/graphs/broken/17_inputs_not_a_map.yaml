# expect: 7:13: 'inputs' must be a map
graph: inputs
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs: read.image
