# expect: 8:7: node 'read': parameter 'path' is given twice
graph: twice
nodes:
  read:
    type: image.Read
    params:
      path: x.png
      path: y.png
