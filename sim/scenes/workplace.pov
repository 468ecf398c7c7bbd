// The ISRA workplace of seed 6.2.3: one object on one of the four
// backgrounds, optionally among clutter. Declarations:
//   Background  1 black velvet (default), 2 conveyor belt, 3 calibration plate,
//               4 cardboard with tape
//   Object      0 none, 1 power socket (default), 2 motor housing ("bug"),
//               3 milk carton
//   Clutter     0 single object (default), 1 surrounded without occlusion,
//               2 surrounded with at least one occluder
//   ObjectX, ObjectY (metres), ObjectYaw (radians): the object's placement.
// Lights A and B come from the sim (VisatecLightA / VisatecLightB).
#include "objects/power_socket.inc"
#include "objects/motor_housing.inc"
#include "objects/milk_carton.inc"
#include "objects/clutter.inc"
#include "backgrounds/black_velvet.inc"
#include "backgrounds/conveyor_belt.inc"
#include "backgrounds/calibration_plate.inc"
#include "backgrounds/cardboard_tape.inc"
#ifndef (Background) #declare Background = 1; #end
#ifndef (Object) #declare Object = 1; #end
#ifndef (Clutter) #declare Clutter = 0; #end
#ifndef (ObjectX) #declare ObjectX = 0; #end
#ifndef (ObjectY) #declare ObjectY = 0; #end
#ifndef (ObjectYaw) #declare ObjectYaw = 0; #end

background { color rgb 0 }
#switch (Background)
  #case (1) object { BlackVelvet transform { VisatecWorld } } #break
  #case (2) object { ConveyorBelt transform { VisatecWorld } } #break
  #case (3)
    object { CalibrationPlate(9, 6, 0.03) transform { VisatecWorld } }
    plane { z, -0.005 pigment { color rgb 0.1 } transform { VisatecWorld } }
  #break
  #case (4) object { CardboardTape transform { VisatecWorld } } #break
  #else #error "Background must be 1, 2, 3 or 4"
#end

#if (Object != 0)
  #declare WorkplaceObject = union {
    #switch (Object)
      #case (1) object { PowerSocket } #break
      #case (2) object { MotorHousing } #break
      #case (3) object { MilkCarton } #break
      #else #error "Object must be 0, 1, 2 or 3"
    #end
    rotate <0, 0, degrees(ObjectYaw)> translate <ObjectX, ObjectY, 0>
  }
  object { WorkplaceObject transform { VisatecWorld } }
#end

#if (Clutter >= 1)
  union {
    object { ClutterMug translate <-0.16, 0.1, 0> }
    object { ClutterBlock rotate <0, 0, 25> translate <0.15, 0.11, 0> }
    object { ClutterTapeRoll translate <0.17, -0.1, 0> }
    object { ClutterBolt rotate <0, 0, -40> translate <-0.14, -0.11, 0> }
    #if (Clutter >= 2)
      // The occluder: a screwdriver lying across the socket or the motor,
      // a mug in front of the carton.
      #switch (Object)
        #case (1) object { ClutterScrewdriver rotate <0, 0, 70> translate <ObjectX + 0.02, ObjectY, 0.035> } #break
        #case (2) object { ClutterScrewdriver rotate <0, 0, 70> translate <ObjectX + 0.02, ObjectY, 0.108> } #break
        #case (3) object { ClutterMug translate <ObjectX + 0.03, ObjectY - 0.085, 0> } #break
      #end
    #end
    transform { VisatecWorld }
  }
#end
