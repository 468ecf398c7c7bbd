#pragma once
// Harris corner detector (Harris & Stephens 1988): R = det(M) - k trace(M)^2 of
// the structure tensor M = w * [Ix^2, IxIy; IxIy, Iy^2], with Gaussian
// derivatives at derivative_sigma and a Gaussian (or box) window w at
// integration_sigma. The seed's "harris, nms" is subpixel = false, "harris,
// subpix" is subpixel = true (quadratic fit to the 3x3 response).
#include <string>

#include <opencv2/core/mat.hpp>

#include "visatec/engine/formats/keypoints.hpp"

namespace visatec::features {

enum class HarrisWindow {
  Gaussian,  // integration_sigma
  Box,       // window_size x window_size, unnormalised, as cv::cornerHarris's blockSize
};

struct HarrisOptions {
  double derivative_sigma = 1.0;   // pixels
  double integration_sigma = 2.0;  // pixels (Gaussian window)
  double k = 0.04;
  double threshold = 0.01;  // fraction of the image's largest response
  int nms_radius = 3;       // pixels; maxima closer than this are suppressed
  bool subpixel = false;
  int max_keypoints = 0;  // strongest first; <= 0: all above threshold
  HarrisWindow window = HarrisWindow::Gaussian;
  int window_size = 3;  // Box only, odd

  template <class Schema>
  static void describe(Schema& s) {
    using O = HarrisOptions;
    s.field("derivative_sigma", &O::derivative_sigma, "Gaussian derivative scale, pixels").range(0.3, 20);
    s.field("integration_sigma", &O::integration_sigma, "Gaussian window scale, pixels").range(0.3, 50);
    s.field("k", &O::k, "Harris k").range(0.0, 0.25);
    s.field("threshold", &O::threshold, "minimum response as a fraction of the image's largest").range(0.0, 1.0);
    s.field("nms_radius", &O::nms_radius, "non-maximum suppression radius, pixels").range(1, 100);
    s.field("subpixel", &O::subpixel,
            "quadratic sub-pixel fit of each peak (the seed's \"harris, subpix\"); false: pixel maxima "
            "(\"harris, nms\")");
    s.field("max_keypoints", &O::max_keypoints, "keep the strongest N; 0: all").range(0, 1000000);
    s.field("window", &O::window, "integration window",
            {{"gaussian", HarrisWindow::Gaussian}, {"box", HarrisWindow::Box}});
    s.field("window_size", &O::window_size, "box window side (odd), as cv::cornerHarris's blockSize").range(1, 99);
    s.rule("window_size", [](const O& o) -> std::string {
      if (o.window == HarrisWindow::Box && o.window_size % 2 == 0)
        return "must be odd with window: box, got " + std::to_string(o.window_size);
      return {};
    });
  }
};

// The Harris response of `image` (any depth/channels to_grey_double accepts;
// grey scaled to [0, 1]), CV_64F, same size.
cv::Mat harris_response(const cv::Mat& image, const HarrisOptions& parameters);

// The response from given derivative images (CV_64F), for callers with their
// own gradients (and for comparison with cv::cornerHarris's Sobel gradients).
cv::Mat harris_response_from_gradients(const cv::Mat& ix, const cv::Mat& iy, const HarrisOptions& parameters);

// Corners, strongest first. Each keypoint has response R and attributes
// "derivative_sigma", "integration_sigma".
Keypoints harris_corners(const cv::Mat& image, const HarrisOptions& parameters);

}  // namespace visatec::features
