# expect: 9:7: input 'image' is connected twice
graph: twice
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs:
      image: read.image
      image: read.image
