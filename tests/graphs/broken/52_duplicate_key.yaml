# expect: 5:1: top-level key 'graph' is given twice
graph: twice
nodes:
  read: {type: image.Read, params: {path: x.png}}
graph: again
