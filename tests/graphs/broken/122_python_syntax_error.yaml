# expect: 3:10: Python file
graph: python_syntax_error
python: [python/syntax_error.py]
nodes: {}
