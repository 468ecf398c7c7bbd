# expect: 7:15: node 'pose' (silhouette.Pose): parameter 'levels': level 2 must be a whole number of phase vectors in [1, 1000]
graph: silhouette_pose_level_not_whole
nodes:
  pose:
    type: silhouette.Pose
    params:
      levels: [5, 7.5, 20]
