# args: --set plugin=@TEST_PLUGIN@
# expect: 10:28: node 'clamp' (test.Clamp): parameter 'high': must be at least 'low'
graph: option_rule
params: {plugin: none}
plugins: ["${plugin}"]
nodes:
  count: {type: test.Counter}
  clamp:
    type: test.Clamp
    params: {low: 5, high: 1}
    inputs: {value: count.value}
