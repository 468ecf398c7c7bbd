# expect: 4:3: unknown run setting 'max_tick'; did you mean 'max_ticks'?
graph: run
run:
  max_tick: 10
nodes:
  read: {type: image.Read, params: {path: x.png}}
