# expect: 7:18: parameter 'to' = "gray" is not one of: grey, float32, u8
graph: choice
nodes:
  read: {type: image.Read, params: {path: x.png}}
  convert:
    type: image.Convert
    params: {to: gray}
    inputs: {image: read.image}
