# args: --set plugin=@TEST_PLUGIN@
# expect: 12:54: feedback seed for add.other is not a valid 'float'
graph: seed
params: {plugin: none}
plugins: ["${plugin}"]
nodes:
  count: {type: test.Counter}
  add:
    type: test.Add
    inputs:
      value: count.value
      other: {from: add.value, feedback: true, seed: lots}
