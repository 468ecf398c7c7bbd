# expect: 8:18: tensor.db': is corrupt (checksum mismatch)
graph: tensor_corrupt_database
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  pose:
    type: pose.Tensor
    params:
      knowledge: data/knowledge_corrupt_tensor
    inputs: {image: read.image}
