# pose.Tensor in the servo loop over the tiny committed knowledge base
# (data/knowledge: four 40x30 views of the power socket, trained with every
# estimator of the catalog), its hypotheses ranked by location, drawn and
# written as JSON.
graph: pose_tensor_in_loop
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
  tensor:
    type: pose.Tensor
    params: {knowledge: data/knowledge/power_socket, hypotheses: 5, rank_by_location: true}
    inputs: {image: camera.image, camera: camera.camera}
  overlay:
    type: pose.Overlay
    params: {knowledge: data/knowledge/power_socket}
    inputs: {image: camera.image, hypotheses: tensor.hypotheses}
  json: {type: pose.WriteJson, params: {path: "hypotheses/{tick}.json"}, inputs: {hypotheses: tensor.hypotheses}}
