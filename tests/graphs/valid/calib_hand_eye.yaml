# calib.HandEye beside the robot and the POV-Ray camera: the tool moves by
# servo.SearchAndCenter's commands, the camera views the chessboard scene,
# the hand-eye node solves from the robot states and the board images.
graph: calib_hand_eye
nodes:
  robot:
    type: robot.Robot
    params: {backend: sim}
    inputs:
      command: {from: supervisor.command, feedback: true, seed: hold}
  camera:
    type: camera.Sim
    params: {scene: ../../../sim/scenes/calibration_plate.pov, width: 80, height: 60, fov_deg: 50}
    inputs: {state: robot.state}
  estimate: {type: pose.Moments2D, inputs: {image: camera.image}}
  supervisor:
    type: servo.SearchAndCenter
    inputs: {state: robot.state, estimate: estimate.estimate, camera: camera.camera}
  hand_eye:
    type: calib.HandEye
    inputs: {state: robot.state, image: camera.image, camera: camera.camera}
