# expect: 3:10: class Scale: parameter 'factor' has neither a default nor a type
graph: python_param_without_type
python: [python/param_without_type.py]
nodes: {}
