# expect: 3:10: class Blur: type 'Blur' is not area.CamelCase
graph: python_bad_type_name
python: [python/bad_type_name.py]
nodes: {}
