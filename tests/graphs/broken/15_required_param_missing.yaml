# expect: 6:13: needs parameter 'path' (string)
graph: required
nodes:
  read:
    type: image.Read
    params: {grayscale: true}
