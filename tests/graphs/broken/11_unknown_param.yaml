# expect: 7:14: has no parameter 'sigm'; did you mean 'sigma'?
graph: typo
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    params: {sigm: 2.0}
    inputs: {image: read.image}
