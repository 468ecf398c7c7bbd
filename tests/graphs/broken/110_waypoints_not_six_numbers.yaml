# expect: 6:21: node 'path' (robot.Waypoints): parameter 'poses': needs six numbers a pose, 7 given
graph: waypoints_not_six_numbers
nodes:
  path:
    type: robot.Waypoints
    params: {poses: [0, 0, 0.5, 3.14159, 0, 0, 0.1]}
  robot: {type: robot.Robot, params: {backend: sim}, inputs: {command: path.command}}
