// A fictitious milk carton (seed fig. 6.8), world coordinates (metres, z up):
// standing on z = 0, centred on the z axis, front face towards -y.
// 70 x 70 mm, 195 mm body, gable top to 240 mm. Procedural print instead of
// the seed's bitmap: white board, blue band, black-and-white cow spots, a red
// logo disc on the front and a date stripe on the side.
#declare MilkCartonWidth = 0.07;
#declare MilkCartonBody = 0.195;

#declare MilkCartonBoard = finish { ambient 0.08 diffuse 0.8 specular 0.15 roughness 0.05 }

#declare MilkCartonPrint = texture {
  pigment {
    gradient z
    color_map {
      [0.00 color rgb <0.95, 0.95, 0.93>]
      [0.18 color rgb <0.95, 0.95, 0.93>]
      [0.18 color rgb <0.10, 0.25, 0.75>]
      [0.30 color rgb <0.10, 0.25, 0.75>]
      [0.30 color rgb <0.95, 0.95, 0.93>]
      [1.00 color rgb <0.95, 0.95, 0.93>]
    }
    scale MilkCartonBody
  }
  finish { MilkCartonBoard }
}
#declare MilkCartonSpots = texture {
  pigment {
    bozo turbulence 0.4 octaves 3 lambda 2.2
    color_map { [0.0 color rgbt <1, 1, 1, 1>] [0.62 color rgbt <1, 1, 1, 1>] [0.62 color rgb 0.04] [1.0 color rgb 0.04] }
    scale 0.018
  }
  finish { MilkCartonBoard }
}

#declare MilkCarton = union {
  box {
    <-MilkCartonWidth / 2, -MilkCartonWidth / 2, 0>, <MilkCartonWidth / 2, MilkCartonWidth / 2, MilkCartonBody>
    texture { MilkCartonPrint }
    // Cow spots only on the upper white part of the body.
    texture { MilkCartonSpots
    }
  }
  // Gable top: a prism along x, ridge at 240 mm, and the sealed fin on top.
  prism {
    linear_sweep linear_spline -MilkCartonWidth / 2, MilkCartonWidth / 2, 4,
    <-MilkCartonWidth / 2, 0>, <MilkCartonWidth / 2, 0>, <0, 0.045>, <-MilkCartonWidth / 2, 0>
    rotate <0, 0, 90>
    translate <0, 0, MilkCartonBody>
    texture { pigment { color rgb <0.95, 0.95, 0.93> } finish { MilkCartonBoard } }
  }
  box { <-MilkCartonWidth / 2, -0.002, MilkCartonBody + 0.044>, <MilkCartonWidth / 2, 0.002, MilkCartonBody + 0.056>
    texture { pigment { color rgb <0.10, 0.25, 0.75> } finish { MilkCartonBoard } } }
  // Red logo disc on the front (-y) face and a date stripe on the +x side.
  cylinder { <0, -MilkCartonWidth / 2 - 0.0004, 0.12>, <0, -MilkCartonWidth / 2 + 0.0001, 0.12>, 0.022
    texture { pigment { color rgb <0.8, 0.08, 0.05> } finish { MilkCartonBoard } } }
  cylinder { <0, -MilkCartonWidth / 2 - 0.0006, 0.12>, <0, -MilkCartonWidth / 2, 0.12>, 0.012
    texture { pigment { color rgb <0.95, 0.85, 0.2> } finish { MilkCartonBoard } } }
  box { <MilkCartonWidth / 2 - 0.0001, -0.025, 0.155>, <MilkCartonWidth / 2 + 0.0004, 0.025, 0.165>
    texture { pigment { color rgb 0.05 } finish { MilkCartonBoard } } }
}
