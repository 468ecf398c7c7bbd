// Background 2 of the seed (6.2.3): a conveyor belt running along x: dark
// grey rubber with transverse ribs, 400 mm wide, aluminium side rails, the
// floor below. Top of the belt at z = 0.
#declare ConveyorBeltWidth = 0.4;
#declare ConveyorBelt = union {
  box {
    <-2, -ConveyorBeltWidth / 2, -0.01>, <2, ConveyorBeltWidth / 2, 0>
    pigment { granite color_map { [0 color rgb 0.06] [1 color rgb 0.1] } scale 0.004 }
    normal { gradient x 0.6 triangle_wave scale 0.008 }
    finish { ambient 0.04 diffuse 0.6 specular 0.1 roughness 0.1 }
  }
  box { <-2, -ConveyorBeltWidth / 2 - 0.03, -0.05>, <2, -ConveyorBeltWidth / 2, 0.025> }
  box { <-2, ConveyorBeltWidth / 2, -0.05>, <2, ConveyorBeltWidth / 2 + 0.03, 0.025> }
  plane { z, -0.4 pigment { color rgb 0.3 } finish { ambient 0.05 diffuse 0.5 } }
  pigment { color rgb 0.75 }
  finish { ambient 0.05 diffuse 0.5 metallic specular 0.6 roughness 0.03 }
}
