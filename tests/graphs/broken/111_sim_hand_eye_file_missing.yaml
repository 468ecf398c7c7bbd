# expect: 8:29: hand-eye file does not exist
graph: sim_hand_eye_file_missing
nodes:
  path: {type: robot.Waypoints, params: {poses: [0, 0, 0.5, 3.14159, 0, 0]}}
  robot: {type: robot.Robot, params: {backend: sim}, inputs: {command: path.command}}
  camera:
    type: camera.Sim
    params: {hand_eye_file: no_such_hand_eye.yaml, scene: ../../../sim/scenes/workplace.pov, width: 40, height: 30}
    inputs: {state: robot.state}
