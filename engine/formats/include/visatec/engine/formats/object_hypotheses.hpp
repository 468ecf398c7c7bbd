#pragma once
// ObjectHypotheses: what every pose estimator outputs (seed 4.5.1: five
// guesses per algorithm, each with a confidence). A hypothesis is the full
// 6-DOF pose cMo (object in camera) together with the view labels of the seed
// (4.2.2, fig. 4.6): the pose angles theta and phi of the viewing direction on
// the training half-sphere, the in-plane rotation alpha, the scale relative to
// the training view and the image position (u, v) of the object's reference
// point.
#include <string>
#include <vector>

#include "visatec/engine/formats/pose.hpp"
#include "visatec/engine/value.hpp"

namespace visatec {

struct ObjectHypothesis {
  std::string object;      // the object's name in the knowledge base, e.g. "power_socket"
  std::string algorithm;   // the estimator that produced it, e.g. "ncc_nearest_view"
  Pose cMo;                // object in camera, metres and rotation vector
  double theta = 0.0;      // radians: angle of the viewing direction from the object's z axis
  double phi = 0.0;        // radians: azimuth of the viewing direction about the object's z axis
  double alpha = 0.0;      // radians: rotation in the image plane against the training view
  double scale = 1.0;      // size in the image relative to the training view
  double u = 0.0;          // pixels: image position of the reference point
  double v = 0.0;
  double confidence = 0.0;  // in [0, 1]
};

struct ObjectHypotheses {
  std::vector<ObjectHypothesis> ranked;  // best first (highest confidence)

  bool empty() const { return ranked.empty(); }
  // Sorts by confidence, highest first; ties keep their order.
  void rank();
};

}  // namespace visatec

VISATEC_VALUE_TYPE(visatec::ObjectHypotheses, "object_hypotheses")
