# expect: 3:6: 'run' must be a map (max_ticks, threads, max_in_flight), not a scalar
graph: run
run: 10
nodes:
  read: {type: image.Read, params: {path: x.png}}
