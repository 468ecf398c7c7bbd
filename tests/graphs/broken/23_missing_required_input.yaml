# expect: 5:3: required input 'mask' (image) is not connected
graph: missing
nodes:
  read: {type: image.Read, params: {path: x.png}}
  mask:
    type: image.Mask
    inputs: {image: read.image}
