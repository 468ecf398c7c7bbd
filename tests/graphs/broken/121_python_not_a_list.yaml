# expect: 3:9: 'python' must be a list of Python file paths, not a scalar
graph: python_not_a_list
python: python/valid_nodes.py
nodes: {}
