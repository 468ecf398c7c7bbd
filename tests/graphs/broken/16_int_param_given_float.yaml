# expect: 7:21: parameter 'ksize' expects int, got '3.5'
graph: int
nodes:
  read: {type: image.Read, params: {path: x.png}}
  sobel:
    type: image.Sobel
    params: {ksize: 3.5}
    inputs: {image: read.image}
