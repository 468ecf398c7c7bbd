#pragma once
// Orientation tensor T = g_i * (grad I grad I^T): the outer product of Gaussian
// derivative gradients, integrated with a Gaussian (seed 4.2.1: "an outer product
// of gradient vectors and a Gaussian window function with sigma = 1").
#include <array>

#include <opencv2/core/mat.hpp>

namespace visatec::features {

struct OrientationTensorOptions {
  double derivative_sigma = 1.0;   // pixels, Gaussian of the derivative filters
  double integration_sigma = 1.0;  // pixels, Gaussian that integrates the outer products; 0: none

  template <class Schema>
  static void describe(Schema& s) {
    using O = OrientationTensorOptions;
    s.field("derivative_sigma", &O::derivative_sigma, "pixels, scale of the derivative filters").range(0.1, 50);
    s.field("integration_sigma", &O::integration_sigma, "pixels, integration Gaussian; 0: none").range(0, 50);
  }
};

// Grey intensity as CV_32F: colour is converted to grey; 8-bit images are scaled
// to [0, 1], 16-bit by 1/65535, float images are taken as they are.
cv::Mat grey_float_image(const cv::Mat& image);

// Returns a CV_32FC3 image of the same size whose channels are (a, b, c) with
// T = [a b; b c], a = Ix^2, b = Ix Iy, c = Iy^2 (x to the right, y down; eq. 2.10).
// Throws std::invalid_argument for an empty image or non-positive sigmas.
cv::Mat orientation_tensor(const cv::Mat& image, const OrientationTensorOptions& options = {});

// The same as three CV_32F planes (a, b, c), with the work images of the filters:
// the Mats are reused when a call of the same size has run (no allocation in a stream).
struct OrientationTensorPlanes {
  std::array<cv::Mat, 3> abc;
  cv::Mat grey, ix, iy;  // work images
};
void orientation_tensor_planes(const cv::Mat& image, const OrientationTensorOptions& options,
                               OrientationTensorPlanes& planes);

// Sampled 1D Gaussian weights on [-radius, radius], normalised to sum one.
cv::Mat gaussian_kernel(double sigma, int radius);
// Radius (in samples) used for a Gaussian of this sigma: ceil(truncation * sigma), at least 1.
int gaussian_radius(double sigma, double truncation = 3.0);

}  // namespace visatec::features
