# expect: 9:19: node 'pose': parameter 'hypotheses' = 0 is outside its range
graph: two_d_no_hypotheses
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  pose:
    type: pose.TwoD
    params:
      knowledge: data/knowledge_without_pose_estimators
      hypotheses: 0
    inputs: {image: read.image}
