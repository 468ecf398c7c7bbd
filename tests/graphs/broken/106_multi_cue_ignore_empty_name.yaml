# expect: 9:22: node 'fused' (fusion.MultiCue): parameter 'ignore': an empty name
graph: multi_cue_ignore_empty_name
nodes:
  robot: {type: robot.Robot, params: {backend: sim}, inputs: {command: {from: supervisor.command, feedback: true, seed: hold}}}
  camera: {type: camera.Sim, params: {scene: ../../../sim/scenes/workplace.pov, width: 40, height: 30}, inputs: {state: robot.state}}
  estimate: {type: knowledge.Estimate, params: {knowledge: ../valid/data/knowledge/power_socket}, inputs: {image: camera.image, camera: camera.camera}}
  fused:
    type: fusion.MultiCue
    params: {ignore: "estimates_1,,in_plane"}
    inputs: {camera: camera.camera, estimates_1: estimate.hypotheses}
  supervisor:
    type: demonstrator.Supervisor
    params: {optimal_distance: 0.4}
    inputs: {state: robot.state, hypotheses: fused.hypotheses, camera: camera.camera}
