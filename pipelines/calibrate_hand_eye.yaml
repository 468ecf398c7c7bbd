# Eye-in-hand calibration in the sim (seed 6.2: camera and hand-eye are
# calibrated before the experiments): the tool looks at the calibration plate
# from 12 poses (tilted 18 and 28 deg all round, turned about the optical axis), calib.HandEye
# pairs the robot's poses with the board's and writes tMc. The camera's true
# mount (hand_eye) only places the simulated camera; the solver never sees it.
#   visatec run pipelines/calibrate_hand_eye.yaml [--set output=hand_eye.yaml]
graph: calibrate_hand_eye
description: robot.Waypoints -> robot -> camera.Sim on the calibration plate -> calib.HandEye -> tMc YAML
params:
  output: ../build/output/hand_eye.yaml
  hand_eye: [0.03, -0.02, 0.06, 0, 0, 0.05]   # the simulated camera's true mount
  width: 640
  height: 480
nodes:
  path:
    type: robot.Waypoints
    params:
      poses: [-0, -0.28168, 0.52977, -2.6529, -0, -0,
              -0.09386, -0.15925, 0.57081, -2.65068, 0.99723, -0.07686,
              -0.24642, -0.13235, 0.53081, -2.81971, -0.94286, -0.7248,
              -0.18541, 0, 0.57063, -2.23588, 1.87613, -0.35413,
              -0.24642, 0.13235, 0.53081, 2.00487, 1.77445, 0.22921,
              -0.09386, 0.15925, 0.57081, 1.58016, -2.67007, 0.48985,
              -0, 0.28168, 0.52977, 1.41688, 2.45412, -0.61188,
              0.09386, 0.15925, 0.57081, 2.79447, -0.52384, -0.15277,
              0.24642, 0.13235, 0.53081, 2.86975, 0.42833, -0.67549,
              0.18541, 0, 0.57063, 2.5611, -1.47865, -0.40564,
              0.24642, -0.13235, 0.53081, -2.30426, -1.41266, 0.3368,
              0.09386, -0.15925, 0.57081, -1.98572, 2.31537, 0.47412]
  robot:
    type: robot.Robot
    params:
      backend: sim
      start_pose: [0, 0, 0.6, 3.14159265358979, 0, 0]
      workspace_min: [-0.4, -0.4, 0.2]
      workspace_max: [0.4, 0.4, 0.8]
      max_step_translation: 0.5
      max_step_rotation: 3.15   # the waypoints turn up to 180 deg about the optical axis between views
    inputs: {command: path.command}
  camera:
    type: camera.Sim
    params:
      scene: ../sim/scenes/calibration_plate.pov
      hand_eye: "${hand_eye}"
      width: "${width}"
      height: "${height}"
      fov_deg: 40
      antialias: 1
    inputs: {state: robot.state}
  hand_eye:
    type: calib.HandEye
    params: {board_cols: 9, board_rows: 6, square_size: 0.02, path: "${output}"}
    inputs: {state: robot.state, image: camera.image, camera: camera.camera}
