# expect: 7:1: YAML syntax error
graph: bad
nodes:
  read:
    type: image.Read
    params: {path: "x.png", grayscale: true
