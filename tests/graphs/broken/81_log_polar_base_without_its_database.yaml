# expect: 8:18: has no 'log_polar' database (train it with estimators: [log_polar])
graph: log_polar_base_without_its_database
nodes:
  read: {type: image.Read, params: {path: ../../../pipelines/images/*.*}}
  pose:
    type: pose.LogPolar
    params:
      knowledge: data/knowledge_without_pose_estimators
    inputs: {image: read.image}
