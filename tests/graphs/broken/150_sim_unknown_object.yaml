# expect: 8:87: node 'camera' (camera.Sim): parameter 'object': 'teapot' is no sim object (known: power_socket, motor_housing, milk_carton)
graph: sim_unknown_object
nodes:
  path: {type: robot.Waypoints, params: {poses: [0, 0, 0.5, 3.14159, 0, 0]}}
  robot: {type: robot.Robot, params: {backend: sim}, inputs: {command: path.command}}
  camera:
    type: camera.Sim
    params: {scene: ../../../sim/scenes/workplace.pov, width: 40, height: 30, object: teapot}
    inputs: {state: robot.state}
