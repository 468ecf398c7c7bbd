# args: --set sigmaa=3
# expect: 5:3: --set 'sigmaa': the graph has no parameter 'sigmaa'; did you mean 'sigma'?
graph: set
params:
  sigma: 2.0
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    params: {sigma: "${sigma}"}
    inputs: {image: read.image}
