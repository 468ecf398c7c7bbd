# expect: 4:12: run setting 'threads' must be at least 1
graph: run
run:
  threads: 0
nodes:
  read: {type: image.Read, params: {path: x.png}}
