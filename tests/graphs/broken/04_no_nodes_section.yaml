# expect: 2:1: the graph has no 'nodes:' section
graph: empty
description: forgot the nodes
