# knowledge.Estimate, pose.Overlay and pose.WriteJson in the servo loop: the
# reference estimator of a tiny committed knowledge base (data/knowledge: four
# 40x30 views of the power socket, trained with pipelines/train_object.yaml)
# on each rendered view.
graph: pose_hypotheses_in_loop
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
  overlay:
    type: pose.Overlay
    params: {knowledge: data/knowledge/power_socket}
    inputs: {image: camera.image, hypotheses: estimate.hypotheses}
  json: {type: pose.WriteJson, params: {path: "hypotheses/{tick}.json"}, inputs: {hypotheses: estimate.hypotheses}}
