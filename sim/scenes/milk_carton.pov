// Seed 6.3.2's synthetic experiment: the milk carton (fig. 6.8) on a black
// background. Declarations: ObjectX, ObjectY (metres), ObjectYaw (radians).
#include "objects/milk_carton.inc"
#include "backgrounds/black_velvet.inc"
#ifndef (ObjectX) #declare ObjectX = 0; #end
#ifndef (ObjectY) #declare ObjectY = 0; #end
#ifndef (ObjectYaw) #declare ObjectYaw = 0; #end

background { color rgb 0 }
object { BlackVelvet transform { VisatecWorld } }
object { MilkCarton rotate <0, 0, degrees(ObjectYaw)> translate <ObjectX, ObjectY, 0> transform { VisatecWorld } }
