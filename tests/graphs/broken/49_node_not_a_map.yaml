# expect: 4:9: node 'read' must be a map with a 'type:', not a scalar
graph: node
nodes:
  read: image.Read
