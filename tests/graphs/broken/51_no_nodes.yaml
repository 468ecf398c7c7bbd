# expect: 3:8: the graph has no nodes
graph: empty
nodes: {}
