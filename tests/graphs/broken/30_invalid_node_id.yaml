# expect: 5:3: node id 'my.blur' must be an identifier
graph: ids
nodes:
  read: {type: image.Read, params: {path: x.png}}
  my.blur:
    type: image.GaussianBlur
    inputs: {image: read.image}
