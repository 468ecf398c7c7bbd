# The first VISATEC demonstrator loop (seed 6.1.3, states 1 and 2), closed
# through the robot: the camera on the robot's hand renders the workplace with
# POV-Ray, pose.Moments2D finds the object, and the supervisor searches the
# reference plane 0.45 m above the base semi-randomly until the object is
# found, then centres it by moves in that plane.
#
#   visatec run pipelines/servo_center.yaml                       # the sim backend
#   visatec robotd --port 5000 --start 0.2,-0.15,0.45,3.14159265358979,0,0 --max-step-translation 0.7 \
#     --workspace-min -0.4,-0.4,0.2 --workspace-max 0.4,0.4,0.8 &
#   visatec run pipelines/servo_center.yaml --set backend=tcp --set connection=127.0.0.1:5000
#
# Writes OUTPUT/servo.csv (one row per iteration) and OUTPUT/servo_error.png.
graph: servo_center
description: Search the reference plane, find the object, centre it (states 1 and 2)
params:
  backend: sim                 # sim, tcp or serial
  connection: ""               # tcp: host:port; serial: device path
  start: [0.2, -0.15, 0.45, 3.14159265358979, 0, 0]   # sim backend's start pose wMt
  seed: 1                      # of the semi-random search
  scene: ../sim/scenes/workplace.pov
  object: power_socket         # power_socket, motor_housing or milk_carton (camera.Sim object), on black velvet
  placement: "ObjectX=0.08, ObjectY=-0.05, ObjectYaw=0.4"
  output: ../build/output/servo_center
  tolerance: 1.0               # pixels
run:
  max_in_flight: 2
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
      max_step_rotation: 0.35
    inputs:
      command: {from: supervisor.command, feedback: true, seed: hold}
  camera:
    type: camera.Sim
    params:
      scene: "${scene}"
      object: "${object}"
      declarations: "${placement}"
      hand_eye: [0.03, -0.02, 0.06, 0, 0, 0.05]   # tMc: camera beside the tool axis, parallel to it
      width: 320
      height: 240
      fov_deg: 60
      antialias: 2
    inputs: {state: robot.state}
  estimate:
    type: pose.Moments2D
    params: {minimum_area: 40}
    inputs: {image: camera.image}
  supervisor:
    type: servo.SearchAndCenter
    params:
      reference_height: 0.45
      object_plane_z: 0.03
      search_area: [-0.25, 0.25, -0.25, 0.25]
      cells: 3
      seed: "${seed}"
      tolerance_pixels: "${tolerance}"
      max_iterations: 40
    inputs: {state: robot.state, estimate: estimate.estimate, camera: camera.camera}
  log:
    type: servo.Log
    params: {path: "${output}/servo.csv", plot: "${output}/servo_error.png"}
    inputs: {status: supervisor.status}
