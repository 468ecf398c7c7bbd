# expect: 8:14: parameter 'sigma' expects float, got 'wide'
graph: type
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    params:
      sigma: wide
    inputs: {image: read.image}
