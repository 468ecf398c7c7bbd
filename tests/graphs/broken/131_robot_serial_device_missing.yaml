# expect: 8:19: parameter 'connection': serial device '/dev/no-such-robot-tty' does not exist
graph: robot_serial_device_missing
nodes:
  robot:
    type: robot.Robot
    params:
      backend: serial
      connection: /dev/no-such-robot-tty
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
