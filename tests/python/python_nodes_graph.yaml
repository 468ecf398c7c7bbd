# Python nodes only, named by a graph file: the tests run it with visatec run and from Python.
graph: python_nodes_in_graph
python: [nodes_for_tests.py]
nodes:
  numbers: {type: test.Numbers, params: {count: 4}}
  add: {type: test.AddOne, inputs: {value: numbers.value}}
  collect: {type: test.Collect, inputs: {value: add.value}}
