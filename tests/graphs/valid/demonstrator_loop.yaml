# The demonstrator's loop at toy size: the reference estimator of the tiny
# committed knowledge base (data/knowledge), fused over views by
# fusion.MultiCue, drives demonstrator.Supervisor through states 1-4;
# demonstrator.Log writes its CSV beside the build's other outputs.
graph: demonstrator_loop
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
  estimate:
    type: knowledge.Estimate
    params: {knowledge: data/knowledge/power_socket, estimator: ncc_nearest_view}
    inputs: {image: camera.image, camera: camera.camera}
  fused:
    type: fusion.MultiCue
    params: {history_views: 3}
    inputs: {camera: camera.camera, estimates_1: estimate.hypotheses, in_plane: estimate.hypotheses}
  supervisor:
    type: demonstrator.Supervisor
    params: {optimal_view_deg: [10, 0, 0], optimal_distance: 0.4, iterations_per_state: 2, max_iterations: 12}
    inputs: {state: robot.state, hypotheses: fused.hypotheses, camera: camera.camera}
  log:
    type: demonstrator.Log
    params: {path: ../../../build/output/valid_graphs/demonstrator_loop.csv}
    inputs: {status: supervisor.status}
