# expect: 5:11: node 'read': 'type' must be a node type name
graph: type
nodes:
  read:
    type: [image.Read]
