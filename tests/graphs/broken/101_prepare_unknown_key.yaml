# expect: 5:5: unknown prepare key 'unles_exists'
graph: prepare_unknown_key
prepare:
  - graph: ../../../pipelines/example_edges.yaml
    unles_exists: edges.png
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
