# expect: 3:10: class Blur: input 'image': unknown value type 'imgae'; did you mean 'image'?
graph: python_unknown_port_type
python: [python/unknown_port_type.py]
nodes: {}
