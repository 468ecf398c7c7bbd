# expect: 6:22: node 'pose': parameter 'object' = "teapot" is not one of: power_socket, motor_housing, milk_carton
graph: silhouette_pose_unknown_object
nodes:
  pose:
    type: silhouette.Pose
    params: {object: teapot}
