# expect: 7:15: node 'pose' (silhouette.Pose): parameter 'levels': levels must rise, coarse to fine (level 3)
graph: silhouette_pose_levels_not_rising
nodes:
  pose:
    type: silhouette.Pose
    params:
      levels: [5, 20, 10]
