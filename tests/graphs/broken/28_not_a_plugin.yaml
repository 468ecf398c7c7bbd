# expect: 3:11: cannot load plugin
graph: plugins
plugins: [28_not_a_plugin.yaml]
nodes:
  read: {type: image.Read, params: {path: x.png}}
