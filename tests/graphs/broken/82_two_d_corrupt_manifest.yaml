# expect: 8:18: knowledge.yaml': not valid YAML
graph: two_d_corrupt_manifest
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  pose:
    type: pose.TwoD
    params:
      knowledge: data/knowledge_corrupt_manifest
    inputs: {image: read.image}
