#pragma once
// Draws keypoints, their line segments and tensor doublets on an image (seed figs.
// 2.7-2.11): a circle per keypoint, a ray per segment for keypoints carrying
// line<k>_direction attributes (scene tensor features), a segment per doublet.
#include <opencv2/core/mat.hpp>

#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/features/tensor_doublets.hpp"

namespace visatec::features {

struct OverlayStyle {
  double radius = 3.0;        // pixels, keypoint circle
  double line_length = 10.0;  // pixels, segment rays
  int thickness = 1;
};

// A BGR 8-bit copy of `image` (grey or colour, any depth: float images are taken
// as [0, 1]) with the drawing. `doublets` may be null.
cv::Mat draw_keypoint_overlay(const cv::Mat& image, const Keypoints& keypoints, const TensorDoublets* doublets,
                              const OverlayStyle& style = {});

}  // namespace visatec::features
