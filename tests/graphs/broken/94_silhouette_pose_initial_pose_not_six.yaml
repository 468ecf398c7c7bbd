# expect: 7:21: node 'pose': parameter 'initial_pose' needs 6 numbers, got 3
graph: silhouette_pose_initial_pose_not_six
nodes:
  pose:
    type: silhouette.Pose
    params:
      initial_pose: [0, 0, 0.1]
