// A plastic power socket with two electrical outlets (seed 6.2.3, "socket";
// the red one of the experiments), world coordinates: lying on z = 0, centred
// on the z axis, outlets along x. 150 x 75 x 35 mm.
#ifndef (PowerSocketColour) #declare PowerSocketColour = color rgb <0.75, 0.06, 0.05>; #end

#declare PowerSocketPlastic = texture {
  pigment { color PowerSocketColour }
  finish { ambient 0.06 diffuse 0.75 specular 0.35 roughness 0.02 }
}
#declare PowerSocketMetal = texture {
  pigment { color rgb 0.7 }
  finish { ambient 0.05 diffuse 0.5 metallic specular 0.8 roughness 0.01 reflection 0.1 }
}

// One outlet centred on (X, 0): a round recess 16 mm deep with two pin holes
// in its floor and two earthing clips at the rim (Schuko style). The recess
// and holes are cut from the body; the clips are added.
#macro PowerSocketOutletCut(X)
  cylinder { <X, 0, 0.020>, <X, 0, 0.05>, 0.020 }
  cylinder { <X - 0.0095, 0, 0.008>, <X - 0.0095, 0, 0.021>, 0.0025 }
  cylinder { <X + 0.0095, 0, 0.008>, <X + 0.0095, 0, 0.021>, 0.0025 }
#end
#macro PowerSocketOutletClips(X)
  box { <X - 0.003, -0.0205, 0.022>, <X + 0.003, -0.018, 0.034> texture { PowerSocketMetal } }
  box { <X - 0.003, 0.018, 0.022>, <X + 0.003, 0.0205, 0.034> texture { PowerSocketMetal } }
#end

#declare PowerSocket = union {
  difference {
    superellipsoid { <0.25, 0.25> scale <0.075, 0.0375, 0.0175> translate <0, 0, 0.0175> }
    PowerSocketOutletCut(-0.036)
    PowerSocketOutletCut(0.036)
    texture { PowerSocketPlastic }
  }
  PowerSocketOutletClips(-0.036)
  PowerSocketOutletClips(0.036)
  // Cable entry on the -x end.
  cylinder { <-0.075, 0, 0.012>, <-0.11, 0, 0.012>, 0.005 pigment { color rgb 0.05 } finish { specular 0.2 } }
}
