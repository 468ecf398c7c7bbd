# expect: 10:7: has no parameter 'rank_by_location'
graph: two_d_rank_by_location
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  pose:
    type: pose.TwoD
    params:
      knowledge: data/knowledge_without_pose_estimators
      hypotheses: 5
      rank_by_location: true
    inputs: {image: read.image}
