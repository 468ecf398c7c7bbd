# expect: 8:18: tensor.db': is version 1, this build reads version 5
graph: tensor_database_of_another_version
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  pose:
    type: pose.Tensor
    params:
      knowledge: data/knowledge_old_tensor
    inputs: {image: read.image}
