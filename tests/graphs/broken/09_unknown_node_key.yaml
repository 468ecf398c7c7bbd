# expect: 7:5: unknown key 'input'; did you mean 'inputs'?
graph: typo
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    input: {image: read.image}
