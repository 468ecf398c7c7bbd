# expect: 7:19: parameter 'start_pose': [0, 0, 1.5, 3.14159265, 0, 0]: tool z = 1.5 m is outside the workspace [0.05, 1] m
graph: robot_start_outside_workspace
nodes:
  robot:
    type: robot.Robot
    params:
      start_pose: [0, 0, 1.5, 3.14159265358979, 0, 0]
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
