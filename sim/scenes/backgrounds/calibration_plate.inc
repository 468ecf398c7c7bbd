// Background 3 of the seed (6.2.3): a calibration plate, a chessboard that
// OpenCV's findChessboardCorners detects. World coordinates: the plate's top
// at z = 0, the board centred on the origin, its inner-corner grid along +x
// (columns) and +y (rows). Inner corner (row r, column c) lies at
//   ((c - (Cols - 1) / 2) * Square, (r - (Rows - 1) / 2) * Square, 0).
// One white square of margin all round (the detector needs a white border).
// Black squares are 10 micrometres proud of the white plate, so no two
// surfaces coincide.
#declare CalibrationPlateFinish = finish { ambient 0.25 diffuse 0.7 specular 0 }

#macro CalibrationPlate(Cols, Rows, Square)
  union {
    box {
      <-(Cols / 2 + 1.5) * Square, -(Rows / 2 + 1.5) * Square, -0.005>,
      <(Cols / 2 + 1.5) * Square, (Rows / 2 + 1.5) * Square, 0>
      pigment { color rgb 0.9 }
      finish { CalibrationPlateFinish }
    }
    #local Column = 0;
    #while (Column <= Cols)
      #local Row = 0;
      #while (Row <= Rows)
        #if (mod(Column + Row, 2) = 0)
          box {
            <(Column - 1 - (Cols - 1) / 2) * Square, (Row - 1 - (Rows - 1) / 2) * Square, -0.001>,
            <(Column - (Cols - 1) / 2) * Square, (Row - (Rows - 1) / 2) * Square, 0.00001>
            pigment { color rgb 0.03 }
            finish { CalibrationPlateFinish }
          }
        #end
        #local Row = Row + 1;
      #end
      #local Column = Column + 1;
    #end
  }
#end
