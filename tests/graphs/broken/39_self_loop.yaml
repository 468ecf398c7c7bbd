# expect: 9:7: cycle without a feedback edge: a.image -> a.mask
graph: self
nodes:
  read: {type: image.Read, params: {path: x.png}}
  a:
    type: image.Mask
    inputs:
      image: read.image
      mask: a.image
