# expect: 4:5: plugin file 'no/such/libplugin.so' does not exist
graph: plugins
plugins:
  - no/such/libplugin.so
nodes:
  read: {type: image.Read, params: {path: x.png}}
