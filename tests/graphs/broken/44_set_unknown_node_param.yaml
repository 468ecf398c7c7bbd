# args: --set blur.sigm=2
# expect: 1:1: --set 'blur.sigm': node 'blur' (image.GaussianBlur) has no parameter 'sigm'; did you mean 'sigma'?
graph: set
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs: {image: read.image}
