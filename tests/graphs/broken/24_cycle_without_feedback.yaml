# expect: 7:33: cycle without a feedback edge: a.image -> b.image, b.image -> c.image, c.image -> a.mask
graph: loop
nodes:
  read: {type: image.Read, params: {path: x.png}}
  a:
    type: image.Mask
    inputs: {image: read.image, mask: c.image}
  b:
    type: image.GaussianBlur
    inputs: {image: a.image}
  c:
    type: image.GaussianBlur
    inputs:
      image: b.image
