# expect: 9:7: feedback edge c.image -> a.mask has no 'seed:'
graph: loop
nodes:
  read: {type: image.Read, params: {path: x.png}}
  a:
    type: image.Mask
    inputs:
      image: read.image
      mask: {from: c.image, feedback: true}
  c:
    type: image.GaussianBlur
    inputs: {image: a.image}
