# args: --set blurr.sigma=2
# expect: 5:3: --set 'blurr.sigma': the graph has no node 'blurr'; did you mean 'blur'?
graph: set
params:
  sigma: 2.0
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs: {image: read.image}
