# expect: 8:19: parameter 'connection': tcp connection "controller-5000" is not host:port
graph: robot_connection_not_host_port
nodes:
  robot:
    type: robot.Robot
    params:
      backend: tcp
      connection: controller-5000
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
