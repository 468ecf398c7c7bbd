# expect: 8:39: has a 'seed:' but is not a feedback edge
graph: seed
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    inputs:
      image: {from: read.image, seed: 0}
