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
  camera_matrix: [54.949548389092449, 0, 19.5, 0, 54.949548389092449, 14.5,