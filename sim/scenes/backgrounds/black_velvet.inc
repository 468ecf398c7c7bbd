// Background 1 of the seed (6.2.3): black velvet, the training background.
// The plane z = 0 in world coordinates; a faint fibre texture, almost no
// reflection, so objects segment easily.
#declare BlackVelvet = plane {
  z, 0
  pigment { granite color_map { [0 color rgb 0.008] [1 color rgb 0.025] } scale 0.003 }
  normal { bumps 0.3 scale 0.0015 }
  finish { ambient 0.02 diffuse 0.3 specular 0 }
}
