# args: --set blur.sigma=5000
# expect: 5:3: --set 'blur.sigma': parameter 'sigma' = 5000 is outside its range
graph: set
params:
  sigma: 2.0
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs: {image: read.image}
