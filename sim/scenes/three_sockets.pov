// Three power sockets side by side on black velvet, for the pose estimators'
// test of several objects in one image (seed 4.2.3, fig. 4.10). Placements
// (x, y metres, yaw degrees) match the pose experiments' ground truth
// (tools/pose_experiments): (-0.09, 0.05, 20), (0.1, 0.04, -35), (0, -0.06, 80).
#include "objects/power_socket.inc"
#include "backgrounds/black_velvet.inc"

background { color rgb 0 }
object { BlackVelvet transform { VisatecWorld } }
union {
  object { PowerSocket rotate <0, 0, 20> translate <-0.09, 0.05, 0> }
  object { PowerSocket rotate <0, 0, -35> translate <0.1, 0.04, 0> }
  object { PowerSocket rotate <0, 0, 80> translate <0, -0.06, 0> }
  transform { VisatecWorld }
}
