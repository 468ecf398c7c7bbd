# expect: 9:25: node 'supervisor' (demonstrator.Supervisor): parameter 'knowledge': the knowledge base
graph: supervisor_base_without_optimal_view
nodes:
  robot: {type: robot.Robot, params: {backend: sim}, inputs: {command: {from: supervisor.command, feedback: true, seed: hold}}}
  camera: {type: camera.Sim, params: {scene: ../../../sim/scenes/workplace.pov, width: 40, height: 30}, inputs: {state: robot.state}}
  estimate: {type: knowledge.Estimate, params: {knowledge: ../valid/data/knowledge/power_socket}, inputs: {image: camera.image, camera: camera.camera}}
  supervisor:
    type: demonstrator.Supervisor
    params: {knowledge: ../valid/data/knowledge/power_socket}
    inputs: {state: robot.state, hypotheses: estimate.hypotheses, camera: camera.camera}
