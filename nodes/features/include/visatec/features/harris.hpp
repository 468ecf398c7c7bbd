#pragma once
// Harris corner detector (Harris & Stephens 1988): R = det(M) - k trace(M)^2 of
// the structure tensor M = w * [Ix^2, IxIy; IxIy, Iy^2], with Gaussian
// derivatives at derivative_sigma and a Gaussian (or box) window w at
// integration_sigma. The seed's "harris, nms" is subpixel = false, "harris,
// subpix" is subpixel = true (quadratic fit to the 3x3 response).
#include <opencv2/core/mat.hpp>

#include "visatec/engine/formats/keypoints.hpp"

namespace visatec::features {

enum class HarrisWindow {
  Gaussian,  // integration_sigma
  Box,       // window_size x window_size, unnormalised, as cv::cornerHarris's blockSize
};

struct HarrisParameters {
  double derivative_sigma = 1.0;   // pixels
  double integration_sigma = 2.0;  // pixels (Gaussian window)
  double k = 0.04;
  double threshold = 0.01;  // fraction of the image's largest response
  int nms_radius = 3;       // pixels; maxima closer than this are suppressed
  bool subpixel = false;
  int max_keypoints = 0;  // strongest first; <= 0: all above threshold
  HarrisWindow window = HarrisWindow::Gaussian;
  int window_size = 3;  // Box only, odd
};

// The Harris response of `image` (any depth/channels to_grey_double accepts;
// grey scaled to [0, 1]), CV_64F, same size.
cv::Mat harris_response(const cv::Mat& image, const HarrisParameters& parameters);

// The response from given derivative images (CV_64F), for callers with their
// own gradients (and for comparison with cv::cornerHarris's Sobel gradients).
cv::Mat harris_response_from_gradients(const cv::Mat& ix, const cv::Mat& iy, const HarrisParameters& parameters);

// Corners, strongest first. Each keypoint has response R and attributes
// "derivative_sigma", "integration_sigma".
Keypoints harris_corners(const cv::Mat& image, const HarrisParameters& parameters);

}  // namespace visatec::features
