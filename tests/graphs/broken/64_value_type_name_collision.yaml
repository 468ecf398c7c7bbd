# expect: 5:5: value type 'pose' is registered twice for different C++ types: by built-in
# args: --set plugin=@COLLISION_PLUGIN@
graph: collision
plugins:
  - ${plugin}
params: {plugin: none.so}
nodes:
  read: {type: image.Read, params: {path: x.png}}
