# expect: 6:3: duplicate node id 'blur'
graph: dup
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur: {type: image.GaussianBlur, inputs: {image: read.image}}
  blur: {type: image.GaussianBlur, inputs: {image: read.image}}
