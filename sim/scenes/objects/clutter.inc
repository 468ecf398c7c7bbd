// Clutter for the "surrounded" and "occluded" configurations (seed 6.2.3):
// everyday workshop objects, world coordinates, each standing on z = 0 and
// centred on the z axis.
#declare ClutterPlastic = finish { ambient 0.06 diffuse 0.75 specular 0.3 roughness 0.03 }

// A coffee mug, 80 mm diameter, 95 mm high, with handle towards +x.
#declare ClutterMug = union {
  difference {
    cylinder { <0, 0, 0>, <0, 0, 0.095>, 0.04 }
    cylinder { <0, 0, 0.006>, <0, 0, 0.1>, 0.035 }
  }
  torus { 0.022, 0.006 rotate <90, 0, 0> translate <0.045, 0, 0.05> }
  pigment { color rgb <0.15, 0.45, 0.2> }
  finish { ClutterPlastic }
}
// A wooden block, 60 x 40 x 30 mm.
#declare ClutterBlock = box {
  <-0.03, -0.02, 0>, <0.03, 0.02, 0.03>
  pigment { wood turbulence 0.05 color_map { [0 color rgb <0.75, 0.55, 0.3>] [1 color rgb <0.55, 0.35, 0.15>] }
            scale 0.004 rotate <0, 90, 0> }
  finish { ambient 0.06 diffuse 0.8 }
}
// A roll of adhesive tape, 95 mm outer diameter, 50 mm wide, lying flat.
#declare ClutterTapeRoll = difference {
  cylinder { <0, 0, 0>, <0, 0, 0.05>, 0.0475 }
  cylinder { <0, 0, -0.01>, <0, 0, 0.06>, 0.038 }
  pigment { color rgb <0.85, 0.7, 0.45> }
  finish { ClutterPlastic }
}
// A hex bolt lying on its side, M10 x 60, along x.
#declare ClutterBolt = union {
  prism { linear_sweep linear_spline 0, 0.007, 7,
    <0.0085, 0>, <0.00425, 0.00736>, <-0.00425, 0.00736>, <-0.0085, 0>, <-0.00425, -0.00736>, <0.00425, -0.00736>,
    <0.0085, 0>
    rotate <0, 0, 90> translate <-0.03, 0, 0.0085> }
  cylinder { <-0.03, 0, 0.0085>, <0.03, 0, 0.0085>, 0.005 }
  pigment { color rgb 0.6 }
  finish { metallic specular 0.7 roughness 0.02 diffuse 0.6 }
}
// A screwdriver along x: yellow handle, steel shaft.
#declare ClutterScrewdriver = union {
  cylinder { <-0.1, 0, 0.014>, <-0.01, 0, 0.014>, 0.014 pigment { color rgb <0.9, 0.75, 0.05> } finish { ClutterPlastic } }
  cylinder { <-0.01, 0, 0.014>, <0.09, 0, 0.014>, 0.0035 pigment { color rgb 0.7 } finish { metallic specular 0.8 } }
}
