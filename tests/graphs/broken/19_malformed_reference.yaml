# expect: 7:21: 'read' is not an output reference; write NODE.PORT
graph: ref
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs: {image: read}
