# expect: 9:55: node 'supervisor' (demonstrator.Supervisor): parameter 'optimal_view_deg': theta must be within [0, 90] deg
graph: supervisor_goal_above_half_sphere
nodes:
  robot: {type: robot.Robot, params: {backend: sim}, inputs: {command: {from: supervisor.command, feedback: true, seed: hold}}}
  camera: {type: camera.Sim, params: {scene: ../../../sim/scenes/workplace.pov, width: 40, height: 30}, inputs: {state: robot.state}}
  estimate: {type: knowledge.Estimate, params: {knowledge: ../valid/data/knowledge/power_socket}, inputs: {image: camera.image, camera: camera.camera}}
  supervisor:
    type: demonstrator.Supervisor
    params: {optimal_distance: 0.4, optimal_view_deg: [120, 0, 0]}
    inputs: {state: robot.state, hypotheses: estimate.hypotheses, camera: camera.camera}
