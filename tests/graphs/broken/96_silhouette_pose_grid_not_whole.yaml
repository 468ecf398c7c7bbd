# expect: 7:13: node 'pose' (silhouette.Pose): parameter 'grid': must be whole numbers: an even count of azimuths in [8, 2048], polar rows in [5, 1025]
graph: silhouette_pose_grid_not_whole
nodes:
  pose:
    type: silhouette.Pose
    params:
      grid: [576, 72.5]
