# expect: 8:14: input 'blur.image' must name an output as NODE.PORT, not a list
graph: ref
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs:
      image: [read, image]
