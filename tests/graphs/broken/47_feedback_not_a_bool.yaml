# expect: 9:39: input 'a.mask': 'feedback' must be true or false
graph: loop
nodes:
  read: {type: image.Read, params: {path: x.png}}
  a:
    type: image.Mask
    inputs:
      image: read.image
      mask: {from: c.image, feedback: yes please}
  c:
    type: image.GaussianBlur
    inputs: {image: a.image}
