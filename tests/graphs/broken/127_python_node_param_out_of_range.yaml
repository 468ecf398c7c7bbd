# expect: 8:22: parameter 'factor'
graph: python_node_param_out_of_range
python: [python/valid_nodes.py]
nodes:
  count: {type: py.Count}
  scale:
    type: py.Scale
    params: {factor: 20.0}
    inputs: {value: count.value}
