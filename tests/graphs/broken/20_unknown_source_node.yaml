# expect: 8:14: reads from unknown node 'reed'; did you mean 'read'?
graph: ref
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs:
      image: reed.image
