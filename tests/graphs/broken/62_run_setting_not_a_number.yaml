# expect: 4:14: run setting 'max_ticks' must be a whole number
graph: run
run:
  max_ticks: many
nodes:
  read: {type: image.Read, params: {path: x.png}}
