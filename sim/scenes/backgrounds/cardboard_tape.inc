// Background 4 of the seed (6.2.3): the lid of a cardboard box closed with
// plastic tape. Brown corrugated board at z = 0 (flutes along y), a 50 mm
// strip of shiny tan tape along x through the middle, and the box edge.
#declare CardboardTape = union {
  box {
    <-0.4, -0.3, -0.3>, <0.4, 0.3, 0>
    pigment {
      bozo turbulence 0.3 color_map { [0 color rgb <0.55, 0.40, 0.24>] [1 color rgb <0.62, 0.46, 0.29>] }
      scale 0.03
    }
    normal { gradient x 0.15 sine_wave scale 0.004 }
    finish { ambient 0.05 diffuse 0.8 specular 0 }
  }
  box {
    <-0.4, -0.025, 0>, <0.4, 0.025, 0.0002>
    pigment { color rgbf <0.8, 0.65, 0.4, 0.3> }
    normal { wrinkles 0.05 scale <0.05, 0.01, 0.01> }
    finish { ambient 0.05 diffuse 0.6 specular 0.7 roughness 0.005 reflection 0.05 }
  }
  // The box flap seam under the tape.
  box { <-0.4, -0.0008, -0.002>, <0.4, 0.0008, 0.0001> pigment { color rgb <0.3, 0.2, 0.12> } }
  plane { z, -0.3 pigment { color rgb 0.25 } }
}
