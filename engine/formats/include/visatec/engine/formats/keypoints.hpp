#pragma once
// Keypoints: image features with a position, a response and any number of named
// attributes (orientation, scale, line parameters...), which features.KeypointsWriteJson
// writes out and the overlay draws. Algorithms with richer outputs define their
// own types beside this one.
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core/types.hpp>

#include "visatec/engine/value.hpp"

namespace visatec {

struct Keypoint {
  cv::Point2d position;  // pixels, OpenCV convention (integer = pixel centre)
  double response = 0.0;
  std::vector<std::pair<std::string, double>> attributes;

  double attribute(const std::string& name, double fallback = 0.0) const {
    for (const auto& [key, value] : attributes)
      if (key == name) return value;
    return fallback;
  }
};

using Keypoints = std::vector<Keypoint>;

}  // namespace visatec

VISATEC_VALUE_TYPE(visatec::Keypoints, "keypoints")
