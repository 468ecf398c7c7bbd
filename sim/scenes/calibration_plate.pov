// Calibration plate (background 3) alone, for camera and hand-eye
// calibration. Declarations: BoardCols, BoardRows (inner corners; default
// 9 x 6 as OpenCV's samples), BoardSquare (metres, default 0.02).
#include "backgrounds/calibration_plate.inc"
#ifndef (BoardCols) #declare BoardCols = 9; #end
#ifndef (BoardRows) #declare BoardRows = 6; #end
#ifndef (BoardSquare) #declare BoardSquare = 0.02; #end

background { color rgb 0.1 }
plane { z, -0.2 pigment { color rgb 0.15 } finish { ambient 0.1 diffuse 0.5 } transform { VisatecWorld } }
object { CalibrationPlate(BoardCols, BoardRows, BoardSquare) transform { VisatecWorld } }
