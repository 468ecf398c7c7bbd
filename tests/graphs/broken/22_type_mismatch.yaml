# expect: 8:14: type mismatch: read.path is 'string' but blur.image expects 'image'
graph: types
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs:
      image: read.path
