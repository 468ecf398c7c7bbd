# expect: 7:22: node 'pose': parameter 'search_radius' = 0 is outside its range
graph: silhouette_pose_search_radius_range
nodes:
  pose:
    type: silhouette.Pose
    params:
      search_radius: 0
