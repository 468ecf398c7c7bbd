# expect: 5:3: node 'blur' has no 'type:'
graph: notype
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    params: {sigma: 2}
    inputs: {image: read.image}
