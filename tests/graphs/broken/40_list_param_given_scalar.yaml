# args: --set plugin=@TEST_PLUGIN@
# expect: 7:47: parameter 'count' expects int, got 'many'
graph: list
params: {plugin: none}
plugins: ["${plugin}"]
nodes:
  count: {type: test.Counter, params: {count: many}}
