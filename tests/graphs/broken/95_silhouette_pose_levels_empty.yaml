# expect: 7:15: node 'pose' (silhouette.Pose): parameter 'levels': needs at least one level
graph: silhouette_pose_levels_empty
nodes:
  pose:
    type: silhouette.Pose
    params:
      levels: []
