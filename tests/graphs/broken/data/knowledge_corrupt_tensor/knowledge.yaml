# The object knowledge base (visatec nodes/knowledge/README.md); angles in radians, metres.
format: visatec-knowledge
version: 2
object:
  name: power_socket
  id: 1
  wMo: [0, 0, 0, 0, 0, 0]
camera:
  width: 40
  height: 30
  camera_matrix: [54.949548389092449, 0, 19.5, 0, 54.949548389092449, 14.5, 0, 0, 1]
render:
  scene: ../../../../../sim/scenes/workplace.pov
  declarations: {Background: 1, Clutter: 0, Object: 1, ObjectX: 0, ObjectY: 0, ObjectYaw: 0}
  antialias: 0
  light_a: true
  light_b: true
grids:
  - {theta_from: 0, theta_to: 0.17453292519943295, theta_step: 0.17453292519943295, phi_from: 0, phi_to: 0.17453292519943295, phi_step: 0.17453292519943295, distance: 0.40000000000000002, roll: 0}
estimators:
  - {name: ncc_nearest_view, version: 1, database: ncc_nearest_view.db}
  - {name: tensor, version: 5, database: tensor.db}
optimal_view: ~
views:
  - {id: 0, theta: 0, phi: 0, roll: 0, distance: 0.40000000000000002}
  - {id: 1, theta: 0, phi: 0.17453292519943295, roll: 0, distance: 0.40000000000000002}
  - {id: 2, theta: 0.17453292519943295, phi: 0, roll: 0, distance: 0.40000000000000002}
  - {id: 3, theta: 0.17453292519943295, phi: 0.17453292519943295, roll: 0, distance: 0.40000000000000002}
