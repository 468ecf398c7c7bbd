# args: --set plugin=@TEST_PLUGIN@
# expect: 11:20: node 'clamp' (test.Clamp): parameter 'limits_file': file
graph: option_check
params: {plugin: none}
plugins: ["${plugin}"]
nodes:
  count: {type: test.Counter}
  clamp:
    type: test.Clamp
    params:
      limits_file: no/such/limits.csv
    inputs: {value: count.value}
