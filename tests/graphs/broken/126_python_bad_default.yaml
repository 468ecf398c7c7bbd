# expect: 3:10: node type 'py.Scale': default of
graph: python_bad_default
python: [python/bad_default.py]
nodes: {}
