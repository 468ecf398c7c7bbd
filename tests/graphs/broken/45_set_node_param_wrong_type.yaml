# args: --set blur.sigma=wide
# expect: 5:3: --set 'blur.sigma': node 'blur': parameter 'sigma' expects float, got 'wide'
graph: set
params:
  sigma: 2.0
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs: {image: read.image}
