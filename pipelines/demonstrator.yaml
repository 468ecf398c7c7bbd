# The VISATEC demonstrator (seed 6.1.3, 6.2): the camera on the robot's hand
# searches the reference plane, centres the object, moves on the half-sphere
# to the object's optimal view and centres again in the tangent plane (states
# 1-4), its estimate fused over estimators and views (fusion.MultiCue). The
# object's knowledge base is trained first when it is missing (prepare:).
#
#   visatec run pipelines/demonstrator.yaml
#   visatec run pipelines/demonstrator.yaml --set object_x=-0.05 --set seed=3
#   visatec run pipelines/demonstrator.yaml --set ignore_cues=in_plane --set history_views=1
#   visatec run pipelines/demonstrator.yaml --set object=milk_carton --set train_theta_to=72 \
#     --set train_phi_to=348 --set train_step=12 --set train_distance=0.8 --set train_roll=90 ...
#     (tools/demonstrator_experiments/README.md: the carton's whole settings)
#
# Writes OUTPUT/demonstrator.csv (one row per iteration: state, poses,
# estimate, and the errors against the true object's optimal view) and
# OUTPUT/demonstrator_errors.png, and prints the final errors.
graph: demonstrator
description: Search, centre, move to the optimal view, centre again (states 1-4), over a trained knowledge base
params:
  object: power_socket     # the sim object (camera.Sim object), its knowledge base and silhouette: power_socket, motor_housing, milk_carton
  knowledge: ../build/knowledge
  hand_eye_file: ../build/calibration/hand_eye.yaml   # calib.HandEye's tMc: the loop's camera pose (wMt * tMc)
  camera_mount: [0.03, -0.02, 0.06, 0, 0, 0.05]       # the simulated camera's true tMc: the render only
  output: ../build/output/demonstrator
  backend: sim
  connection: ""
  start: [0.2, -0.15, 0.45, 3.14159265358979, 0, 0]
  reference_height: 0.45   # the search plane of states 1 and 2, tool height above the base, metres
  seed: 1
  object_x: 0.08
  object_y: -0.05
  object_yaw: 0.4
  iterations_per_state: 0
  history_views: 5
  silhouette_views: 8      # views whose outlines silhouette.Pose fits together (1: each view alone): the survey ring, its centre and the current view
  survey_views: 6          # end of state 3: views on a ring around the optimal view for that fit (0: none)
  survey_angle_deg: 25     # the ring's angle from the optimal view
  ignore_cues: ""          # fusion.MultiCue inputs left out, e.g. "estimates_2, in_plane" (tensor alone)
  corrupt_cue: ""          # experiment aid: the fusion input made to fail on purpose from tick corrupt_from on
  corrupt_from: 0
  max_iterations: 60
  width: 320
  height: 240
  persistent: true         # camera.Sim keeps one povray running (false: one povray process per frame)
  train_theta_to: 40       # the training grid (seed 4.2.3: theta 0-40, phi 0-180, 10 deg steps)
  train_phi_from: 0
  train_phi_to: 180
  train_step: 10
  train_distance: 0.4      # the training views' camera distance from the object's reference point, metres
  train_roll: 0            # the training views' camera roll, degrees (90: a tall object's vertical along the image's width)
prepare:
  - graph: calibrate_hand_eye.yaml
    unless_exists: "${hand_eye_file}"
    set:
      output: "${hand_eye_file}"
      hand_eye: "${camera_mount}"
  - graph: train_object.yaml
    unless_exists: "${knowledge}/${object}/knowledge.yaml"
    set:
      object: "${object}"
      knowledge: "${knowledge}"
      width: "${width}"
      height: "${height}"
      theta_to: "${train_theta_to}"
      theta_step: "${train_step}"
      phi_from: "${train_phi_from}"
      phi_to: "${train_phi_to}"
      phi_step: "${train_step}"
      distance: "${train_distance}"
      roll: "${train_roll}"
      optimal_view: true
run:
  max_in_flight: 1
nodes:
  robot:
    type: robot.Robot
    params:
      backend: "${backend}"
      connection: "${connection}"
      start_pose: "${start}"
      workspace_min: [-0.4, -0.4, 0.2]
      workspace_max: [0.4, 0.4, 0.8]
      max_step_translation: 0.7
      max_step_rotation: 0.8
    inputs:
      command: {from: supervisor.command, feedback: true, seed: hold}
  camera:
    type: camera.Sim
    params:
      scene: ../sim/scenes/workplace.pov
      object: "${object}"
      declarations: "ObjectX=${object_x}, ObjectY=${object_y}, ObjectYaw=${object_yaw}"
      hand_eye: "${camera_mount}"
      hand_eye_file: "${hand_eye_file}"
      width: "${width}"
      height: "${height}"
      fov_deg: 40
      antialias: 0
      persistent: "${persistent}"
    inputs: {state: robot.state}
  tensor:
    type: pose.Tensor
    params: {knowledge: "${knowledge}/${object}"}
    inputs: {image: camera.image, camera: camera.camera}
  log_polar:
    type: pose.LogPolar
    params: {knowledge: "${knowledge}/${object}"}
    inputs: {image: camera.image, camera: camera.camera}
  two_d:
    type: pose.TwoD
    params: {knowledge: "${knowledge}/${object}"}
    inputs: {image: camera.image, camera: camera.camera}
  fused:
    type: fusion.MultiCue
    params:
      history_views: "${history_views}"
      forget_factor: 0.7
      ignore: "${ignore_cues}"
      corrupt: "${corrupt_cue}"
      corrupt_from: "${corrupt_from}"
    inputs:
      camera: camera.camera
      estimates_1: tensor.hypotheses
      estimates_2: log_polar.hypotheses
      in_plane: two_d.hypotheses
  refined:
    type: silhouette.Pose
    params: {object: "${object}", hypotheses: 2, history_views: "${silhouette_views}"}
    inputs: {image: camera.image, camera: camera.camera, initial: fused.hypotheses}
  supervisor:
    type: demonstrator.Supervisor
    params:
      knowledge: "${knowledge}/${object}"
      reference_height: "${reference_height}"
      search_area: [-0.25, 0.25, -0.25, 0.25]
      cells: 3
      seed: "${seed}"
      iterations_per_state: "${iterations_per_state}"
      max_iterations: "${max_iterations}"
      survey_views: "${survey_views}"
      survey_angle_deg: "${survey_angle_deg}"
      true_object_pose: ["${object_x}", "${object_y}", 0, 0, 0, "${object_yaw}"]
    inputs: {state: robot.state, hypotheses: refined.hypotheses, camera: camera.camera}
  log:
    type: demonstrator.Log
    params: {path: "${output}/demonstrator.csv", plot: "${output}/demonstrator_errors.png"}
    inputs: {status: supervisor.status}
