# expect: 8:18: node 'pose' (pose.LogPolar): parameter 'knowledge':
graph: log_polar_missing_base
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  pose:
    type: pose.LogPolar
    params:
      knowledge: no/such/knowledge
    inputs: {image: read.image}
