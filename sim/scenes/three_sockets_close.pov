// Three power sockets close together (about 1 cm apart) on black velvet, for
// the pose estimators' test of several objects in one image at the trained
// size (seed 4.2.3, fig. 4.10): within 0.145 m of the origin, so that at 0.45 m
// (0.89 times the training size, inside the trained sizes) every socket's
// centre is well inside a 320x240 view of 40 deg, and turned by -10 to -50 deg
// so that the camera azimuths 0-120 deg of the test see each like a trained view
// (phi 0-180). Placements (x, y metres, yaw degrees) match the pose
// experiments' ground truth (tools/pose_experiments):
// (0.015, 0.085, -10), (0.06, -0.015, -15), (-0.065, -0.055, -50).
#include "objects/power_socket.inc"
#include "backgrounds/black_velvet.inc"

background { color rgb 0 }
object { BlackVelvet transform { VisatecWorld } }
union {
  object { PowerSocket rotate <0, 0, -10> translate <0.015, 0.085, 0> }
  object { PowerSocket rotate <0, 0, -15> translate <0.06, -0.015, 0> }
  object { PowerSocket rotate <0, 0, -50> translate <-0.065, -0.055, 0> }
  transform { VisatecWorld }
}
