# silhouette.Pose refining knowledge.Estimate's hypotheses in the servo loop:
# the reference estimator of the tiny committed knowledge base gives start
# poses, the power socket's low-pass surface model is fitted to the outline
# of each rendered view; a second silhouette.Pose starts from initial_pose
# (the socket at the world origin) with the camera's wMc.
graph: silhouette_pose_in_loop
nodes:
  robot:
    type: robot.Robot
    params: {backend: sim}
    inputs:
      command: {from: supervisor.command, feedback: true, seed: hold}
  camera:
    type: camera.Sim
    params: {scene: ../../../sim/scenes/workplace.pov, width: 40, height: 30, fov_deg: 40}
    inputs: {state: robot.state}
  blob: {type: pose.Moments2D, inputs: {image: camera.image}}
  supervisor:
    type: servo.SearchAndCenter
    inputs: {state: robot.state, estimate: blob.estimate, camera: camera.camera}
  estimate:
    type: knowledge.Estimate
    params: {knowledge: data/knowledge/power_socket, estimator: ncc_nearest_view}
    inputs: {image: camera.image, camera: camera.camera}
  refine:
    type: silhouette.Pose
    params: {object: power_socket, levels: [5, 10, 20, 144], hypotheses: 2}
    inputs: {image: camera.image, camera: camera.camera, initial: estimate.hypotheses}
  from_world:
    type: silhouette.Pose
    params: {object: power_socket, initial_pose: [0, 0, 0, 0, 0, 0], search_radius: 20}
    inputs: {image: camera.image, camera: camera.camera}
