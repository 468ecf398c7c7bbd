# expect: 4:12: prepare graph
graph: prepare_missing_graph
prepare:
  - graph: no_such_graph.yaml
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
