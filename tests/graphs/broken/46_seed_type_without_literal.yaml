# expect: 9:51: feedback edge into a.mask: type 'image' has no YAML form for a seed
graph: loop
nodes:
  read: {type: image.Read, params: {path: x.png}}
  a:
    type: image.Mask
    inputs:
      image: read.image
      mask: {from: c.image, feedback: true, seed: black}
  c:
    type: image.GaussianBlur
    inputs: {image: a.image}
