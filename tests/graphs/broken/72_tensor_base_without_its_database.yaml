# expect: 8:18: has no 'tensor' database (train it with estimators: [tensor])
graph: tensor_base_without_its_database
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  pose:
    type: pose.Tensor
    params:
      knowledge: data/knowledge_without_pose_estimators
    inputs: {image: read.image}
