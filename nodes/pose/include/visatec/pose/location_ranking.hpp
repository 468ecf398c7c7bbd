#pragma once
// Hypotheses ranked by object location (seed 4.2.3, fig. 4.10: with several
// objects in one image the first hypotheses are one for each object). In
// order of confidence, a hypothesis is the first of a new location unless its
// image position (u, v) lies within `radius` times the scale of an earlier
// first (that better hypothesis's scale: the object's image radius at the size
// it was seen at) of that first. The firsts come first, by confidence, then
// all the others, by confidence. Nothing is dropped and no confidence changes,
// so multi-cue fusion still gets every alternative of every location.
#include <cstddef>
#include <vector>

#include "visatec/engine/formats/object_hypotheses.hpp"

namespace visatec::pose {

// The order (indices into `hypotheses`) described above; radius: the
// object's image radius at scale 1 (pixels), 0 for confidence alone. Ties in
// confidence keep their order. Throws std::invalid_argument for a negative or
// non-finite radius.
std::vector<std::size_t> location_order(const std::vector<ObjectHypothesis>& hypotheses, double radius);

// hypotheses.ranked reordered by location_order.
void rank_by_location(ObjectHypotheses& hypotheses, double radius);

// The image radius of an object from its training views (pixels at scale 1):
// the median over the views of the distance from its reference point within
// which 95 % of a view's feature points lie (nearest rank; distances_per_view:
// those distances, a vector a view). For the power socket about its
// circumradius (92 px at 0.4 m against 92 for the body's corners; the cable's
// tip is 121). 0 without points.
double object_image_radius(const std::vector<std::vector<double>>& distances_per_view);

}  // namespace visatec::pose
