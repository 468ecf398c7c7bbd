// A cast metal housing of an electrical motor (seed 6.2.3, "bug"), world
// coordinates: lying on its feet on z = 0, shaft axis along x, centred.
// 160 mm long, 100 mm diameter, cooling fins, terminal box on top.
#declare MotorHousingCast = texture {
  pigment { color rgb <0.42, 0.43, 0.45> }
  normal { granite 0.15 scale 0.002 }
  finish { ambient 0.05 diffuse 0.7 specular 0.25 roughness 0.06 metallic }
}

#declare MotorHousingAxisZ = 0.058;

#declare MotorHousing = union {
  // Body and the fins around it.
  cylinder { <-0.07, 0, MotorHousingAxisZ>, <0.07, 0, MotorHousingAxisZ>, 0.045 }
  #declare MotorHousingFin = 0;
  #while (MotorHousingFin < 12)
    cylinder { <-0.066 + MotorHousingFin * 0.012, 0, MotorHousingAxisZ>,
               <-0.062 + MotorHousingFin * 0.012, 0, MotorHousingAxisZ>, 0.05 }
    #declare MotorHousingFin = MotorHousingFin + 1;
  #end
  // End shields with bearing bosses, the shaft stub.
  cylinder { <-0.08, 0, MotorHousingAxisZ>, <-0.07, 0, MotorHousingAxisZ>, 0.042 }
  cylinder { <0.07, 0, MotorHousingAxisZ>, <0.08, 0, MotorHousingAxisZ>, 0.042 }
  cylinder { <0.08, 0, MotorHousingAxisZ>, <0.09, 0, MotorHousingAxisZ>, 0.016 }
  cylinder { <0.09, 0, MotorHousingAxisZ>, <0.115, 0, MotorHousingAxisZ>, 0.007
    texture { pigment { color rgb 0.8 } finish { metallic specular 0.9 roughness 0.005 reflection 0.2 } } }
  // Mounting feet with bolt holes.
  difference {
    box { <-0.06, -0.055, 0>, <0.06, 0.055, 0.008> }
    cylinder { <-0.045, -0.042, -0.01>, <-0.045, -0.042, 0.02>, 0.005 }
    cylinder { <0.045, -0.042, -0.01>, <0.045, -0.042, 0.02>, 0.005 }
    cylinder { <-0.045, 0.042, -0.01>, <-0.045, 0.042, 0.02>, 0.005 }
    cylinder { <0.045, 0.042, -0.01>, <0.045, 0.042, 0.02>, 0.005 }
  }
  box { <-0.05, -0.03, 0.006>, <0.05, 0.03, MotorHousingAxisZ> }
  // Terminal box on top, with its lid screws.
  box { <-0.025, -0.028, MotorHousingAxisZ + 0.04>, <0.025, 0.028, MotorHousingAxisZ + 0.062> }
  #declare MotorHousingScrew = 0;
  #while (MotorHousingScrew < 4)
    cylinder { <-0.019 + 0.038 * mod(MotorHousingScrew, 2), -0.022 + 0.044 * floor(MotorHousingScrew / 2),
                MotorHousingAxisZ + 0.062>,
               <-0.019 + 0.038 * mod(MotorHousingScrew, 2), -0.022 + 0.044 * floor(MotorHousingScrew / 2),
                MotorHousingAxisZ + 0.065>, 0.003
      texture { pigment { color rgb 0.75 } finish { metallic specular 0.8 } } }
    #declare MotorHousingScrew = MotorHousingScrew + 1;
  #end
  texture { MotorHousingCast }
}
