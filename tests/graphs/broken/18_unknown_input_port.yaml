# expect: 8:7: has no input 'img'
graph: port
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs:
      img: read.image
