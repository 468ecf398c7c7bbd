# expect: 17:27: parameter 'search_area': x_max -0.25 must be above x_min 0.25
graph: supervisor_search_area_reversed
nodes:
  robot:
    type: robot.Robot
    params:
      backend: sim
    inputs:
      command: {from: supervisor.command, feedback: true, seed: hold}
  camera:
    type: camera.Sim
    params: {scene: ../../../sim/scenes/workplace.pov, width: 80, height: 60}
    inputs: {state: robot.state}
  estimate: {type: pose.Moments2D, inputs: {image: camera.image}}
  supervisor:
    type: servo.SearchAndCenter
    params: {search_area: [0.25, -0.25, -0.25, 0.25]}
    inputs: {state: robot.state, estimate: estimate.estimate, camera: camera.camera}
