# expect: 3:10: Python file 'python/no_such_nodes.py' does not exist
graph: python_file_missing
python: [python/no_such_nodes.py]
nodes: {}
