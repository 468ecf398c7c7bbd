# expect: 8:18: two_d.db': is truncated
graph: two_d_truncated_database
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  pose:
    type: pose.TwoD
    params:
      knowledge: data/knowledge_corrupt_two_d
    inputs: {image: read.image}
