# expect: 8:22: parameter 'workspace_max': y = 0.5 is below workspace_min y = 0.6
graph: robot_workspace_min_above_max
nodes:
  robot:
    type: robot.Robot
    params:
      workspace_min: [-0.5, 0.6, 0.05]
      workspace_max: [0.5, 0.5, 1.0]
    inputs:
      command: {from: supervisor.command, feedback: true, seed: hold}
  camera:
    type: camera.Sim
    params: {scene: ../../../sim/scenes/workplace.pov, width: 80, height: 60}
    inputs: {state: robot.state}
  estimate: {type: pose.Moments2D, inputs: {image: camera.image}}
  supervisor:
    type: servo.SearchAndCenter
    inputs: {state: robot.state, estimate: estimate.estimate, camera: camera.camera}
