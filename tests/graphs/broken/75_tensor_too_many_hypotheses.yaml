# expect: 9:19: node 'pose': parameter 'hypotheses' = 101 is outside its range
graph: tensor_too_many_hypotheses
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  pose:
    type: pose.Tensor
    params:
      knowledge: data/knowledge_without_pose_estimators
      hypotheses: 101
    inputs: {image: read.image}
