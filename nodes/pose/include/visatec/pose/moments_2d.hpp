#pragma once
// A simple object estimator for a bright object on a dark background: the
// largest blob above a threshold, its centroid and principal axis from image
// moments. It stands in for the feature-based estimators in the first servo loop.
#include <opencv2/core.hpp>

#include "visatec/engine/formats/object_estimate_2d.hpp"

namespace visatec::pose {

struct Moments2DOptions {
  double threshold = -1;
  // Otsu's method always splits, even a dark image into its texture: an
  // object must stand at least this far above black.
  double minimum_threshold = 30;
  double minimum_area = 50;
  double maximum_area_fraction = 0.5;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("threshold", &Moments2DOptions::threshold,
            "grey level separating object and background; < 0: Otsu's method")
        .range(-1, 255);
    s.field("minimum_threshold", &Moments2DOptions::minimum_threshold,
            "with Otsu's method: the lowest threshold used, so that a dark image's texture is not taken for an "
            "object")
        .range(0, 255);
    s.field("minimum_area", &Moments2DOptions::minimum_area, "pixels; smaller blobs are ignored").minimum(0);
    s.field("maximum_area_fraction", &Moments2DOptions::maximum_area_fraction,
            "blobs covering more of the image are background")
        .range(0, 1);
  }
};

// Confidence: 1 for a blob well inside the image, falling to 0.3 when it
// touches the border (only part of the object is seen, the centroid is biased).
ObjectEstimate2D estimate_object_moments(const cv::Mat& image, const Moments2DOptions& options = {});

}  // namespace visatec::pose
