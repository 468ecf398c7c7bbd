# expect: 9:13: input 'mask.mask' has no 'from: NODE.PORT'
graph: long
nodes:
  read: {type: image.Read, params: {path: x.png}}
  mask:
    type: image.Mask
    inputs:
      image: read.image
      mask: {feedback: false}
