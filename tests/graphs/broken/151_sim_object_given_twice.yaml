# expect: 8:87: node 'camera' (camera.Sim): parameter 'object': names the object, and declarations sets Object too: give it once
graph: sim_object_given_twice
nodes:
  path: {type: robot.Waypoints, params: {poses: [0, 0, 0.5, 3.14159, 0, 0]}}
  robot: {type: robot.Robot, params: {backend: sim}, inputs: {command: path.command}}
  camera:
    type: camera.Sim
    params: {scene: ../../../sim/scenes/workplace.pov, width: 40, height: 30, object: milk_carton, declarations: "Object=1, ObjectX=0.1"}
    inputs: {state: robot.state}
