#include "visatec/features/gaussian_derivative_kernels.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/core.hpp>

namespace visatec::features {

double gaussian_derivative(double sigma, int order, double x) {
  const double s2 = sigma * sigma;
  const double g = std::exp(-x * x / (2.0 * s2)) / (std::sqrt(2.0 * std::numbers::pi) * sigma);
  switch (order) {
    case 0: return g;
    case 1: return -x / s2 * g;
    case 2: return (x * x - s2) / (s2 * s2) * g;
    case 3: return -(x * x * x - 3.0 * x * s2) / (s2 * s2 * s2) * g;
    default: throw std::invalid_argument("gaussian_derivative: order must be 0..3");
  }
}

int gaussian_kernel_radius(double sigma, double truncate) {
  if (!(sigma > 0.0)) throw std::invalid_argument("gaussian_kernel_radius: sigma must be positive");
  return std::max(1, static_cast<int>(std::ceil(truncate * sigma)));
}

cv::Mat gaussian_derivative_correlation_kernel(double sigma, int order, double truncate) {
  const int radius = gaussian_kernel_radius(sigma, truncate);
  cv::Mat kernel(2 * radius + 1, 1, CV_64F);
  double sum = 0.0;
  for (int t = -radius; t <= radius; ++t) {
    kernel.at<double>(t + radius) = gaussian_derivative(sigma, order, -static_cast<double>(t));
    sum += kernel.at<double>(t + radius);
  }
  if (order == 0) kernel /= sum;
  return kernel;
}

}  // namespace visatec::features
