# expect: 9:23: node 'fused' (fusion.MultiCue): parameter 'corrupt': 'tensor' is not an input
graph: multi_cue_corrupt_unknown_input
nodes:
  robot: {type: robot.Robot, params: {backend: sim}, inputs: {command: {from: supervisor.command, feedback: true, seed: hold}}}
  camera: {type: camera.Sim, params: {scene: ../../../sim/scenes/workplace.pov, width: 40, height: 30}, inputs: {state: robot.state}}
  estimate: {type: knowledge.Estimate, params: {knowledge: ../valid/data/knowledge/power_socket}, inputs: {image: camera.image, camera: camera.camera}}
  fused:
    type: fusion.MultiCue
    params: {corrupt: tensor}
    inputs: {camera: camera.camera, estimates_1: estimate.hypotheses}
  supervisor:
    type: demonstrator.Supervisor
    params: {optimal_distance: 0.4}
    inputs: {state: robot.state, hypotheses: fused.hypotheses, camera: camera.camera}
