# expect: 7:21: parameter 'sigma' = -1 is outside its range [0.01, 1000]
graph: range
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    params: {sigma: -1}
    inputs: {image: read.image}
