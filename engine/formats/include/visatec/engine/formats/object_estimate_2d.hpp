#pragma once
// ObjectEstimate2D: where an object stands in the image, for the search and
// centring states: image position, in-plane angle and a confidence in [0, 1].
#include <opencv2/core/types.hpp>

#include "visatec/engine/value.hpp"

namespace visatec {

struct ObjectEstimate2D {
  bool found = false;
  cv::Point2d position;  // pixels (OpenCV convention: integer = pixel centre)
  double angle = 0.0;    // radians, principal axis against the image x axis, in (-pi/2, pi/2]
  double area = 0.0;     // pixels
  double confidence = 0.0;
};

}  // namespace visatec

VISATEC_VALUE_TYPE(visatec::ObjectEstimate2D, "object_estimate_2d")
