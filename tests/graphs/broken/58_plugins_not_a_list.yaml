# expect: 3:10: 'plugins' must be a list of library paths, not a scalar
graph: plugins
plugins: libplugin.so
nodes:
  read: {type: image.Read, params: {path: x.png}}
