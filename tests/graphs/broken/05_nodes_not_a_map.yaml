# expect: 4:3: 'nodes' must be a map
graph: list
nodes:
  - read
  - blur
