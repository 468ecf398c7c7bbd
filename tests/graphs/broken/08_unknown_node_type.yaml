# expect: 6:11: unknown node type 'image.GausianBlur'; did you mean 'image.GaussianBlur'?
graph: typo
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GausianBlur
    inputs: {image: read.image}
