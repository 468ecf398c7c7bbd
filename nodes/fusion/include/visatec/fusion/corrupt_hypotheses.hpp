#pragma once
// An experiment aid, never part of a working system: an estimator made to fail
// on purpose (seed 6.4.4, figs. 6.19-6.21 bottom). Every hypothesis keeps its
// image position, depth and confidence, but its rotation is turned by a fixed
// angle about an axis of the object (x + z, normalised), so it is confidently
// wrong in its view direction and its roll alike, the same way every time.
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"

namespace visatec::fusion {

// `hypotheses` with each cMo turned by `angle` radians about the object's
// (1, 0, 1) axis through its origin; the view labels (theta, phi, alpha, u, v)
// are recomputed for `camera`.
ObjectHypotheses corrupt_hypotheses(const ObjectHypotheses& hypotheses, double angle, const CameraModel& camera);

}  // namespace visatec::fusion
