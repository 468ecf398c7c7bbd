# expect: 8:14: has no output 'images'; did you mean 'image'?
graph: ref
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs:
      image: read.images
