#pragma once
// A simple object estimator for a bright object on a dark background: the
// largest blob above a threshold, its centroid and principal axis from image
// moments. It stands in for the feature-based estimators in the first servo loop.
#include <opencv2/core.hpp>

#include "visatec/pose/object_estimate.hpp"

namespace visatec::pose {

struct Moments2DOptions {
  double threshold = -1;         // grey level; < 0: Otsu's threshold
  // Otsu's method always splits, even a dark image into its texture: an
  // object must stand at least this far above black.
  double minimum_threshold = 30;
  double minimum_area = 50;      // pixels: smaller blobs are noise
  double maximum_area_fraction = 0.5;  // of the image: larger means background, not an object
};

// Confidence: 1 for a blob well inside the image, falling to 0.3 when it
// touches the border (only part of the object is seen, the centroid is biased).
ObjectEstimate2D estimate_object_moments(const cv::Mat& image, const Moments2DOptions& options = {});

}  // namespace visatec::pose
