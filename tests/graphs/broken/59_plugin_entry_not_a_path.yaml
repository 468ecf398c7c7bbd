# expect: 4:5: a plugin entry must be a path, not a map
graph: plugins
plugins:
  - {path: libplugin.so}
nodes:
  read: {type: image.Read, params: {path: x.png}}
