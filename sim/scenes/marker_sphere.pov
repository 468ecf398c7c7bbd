// A small self-lit white sphere on black: the projection test's target.
// Declarations (metres, world frame): MarkerX, MarkerY, MarkerZ, MarkerRadius.
#ifndef (MarkerX) #declare MarkerX = 0; #end
#ifndef (MarkerY) #declare MarkerY = 0; #end
#ifndef (MarkerZ) #declare MarkerZ = 0; #end
#ifndef (MarkerRadius) #declare MarkerRadius = 0.005; #end

background { color rgb 0 }
sphere {
  <MarkerX, MarkerY, MarkerZ>, MarkerRadius
  pigment { color rgb 1 }
  finish { ambient 0 emission 1 diffuse 0 specular 0 }
  no_shadow
  transform { VisatecWorld }
}
