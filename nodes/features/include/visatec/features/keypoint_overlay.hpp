#pragma once
// Draws keypoints, their line segments and tensor doublets on an image (seed figs.
// 2.7-2.11): a circle per keypoint, a ray per segment for keypoints carrying
// line<k>_direction attributes (scene tensor features), a segment per doublet and,
// optionally, the segments' covariance ellipses.
#include <opencv2/core/mat.hpp>

#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/features/tensor_doublets.hpp"

namespace visatec::features {

struct KeypointOverlayOptions {
  double radius = 3.0;        // pixels, keypoint circle
  double line_length = 10.0;  // pixels, segment rays
  int thickness = 1;
  // Also an ellipse per segment at its centre of gravity (seed figs. 2.8, 2.9), from the
  // line<k>_centre_* and line<k>_covariance_* attributes. Semi-axes: the square roots
  // of the covariance eigenvalues (standard deviations; the seed's eigenvalues
  // themselves are px^2 and would not fit the window).
  bool covariance = false;

  template <class Schema>
  static void describe(Schema& s) {
    using O = KeypointOverlayOptions;
    s.field("radius", &O::radius, "pixels, keypoint circles").range(0, 1000);
    s.field("line_length", &O::line_length, "pixels, segment rays").range(0, 1000);
    s.field("thickness", &O::thickness, "pixels").range(1, 50);
    s.field("covariance", &O::covariance, "also draw each segment's covariance ellipse (standard deviations)");
  }
};

// A BGR 8-bit copy of `image` (grey or colour, any depth: float images are taken
// as [0, 1]) with the drawing. `doublets` may be null.
cv::Mat draw_keypoint_overlay(const cv::Mat& image, const Keypoints& keypoints, const TensorDoublets* doublets,
                              const KeypointOverlayOptions& style = {});

}  // namespace visatec::features
