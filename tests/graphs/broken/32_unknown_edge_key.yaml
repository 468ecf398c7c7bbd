# expect: 9:32: unknown key 'feedbak'; did you mean 'feedback'?
graph: long
nodes:
  read: {type: image.Read, params: {path: x.png}}
  mask:
    type: image.Mask
    inputs:
      image: read.image
      mask: {from: read.image, feedbak: true}
