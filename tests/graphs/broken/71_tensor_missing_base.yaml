# expect: 8:18: node 'pose' (pose.Tensor): parameter 'knowledge':
graph: tensor_missing_base
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  pose:
    type: pose.Tensor
    params:
      knowledge: no/such/knowledge
    inputs: {image: read.image}
