# expect: 9:21: unresolved ${sigm}: the graph has no parameter 'sigm'; did you mean 'sigma'?
graph: params
params:
  sigma: 2.0
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    params: {sigma: "${sigm}"}
    inputs: {image: read.image}
