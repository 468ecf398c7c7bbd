#include "visatec/features/harris.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "visatec/features/gaussian_derivative_kernels.hpp"
#include "visatec/features/point_feature_input.hpp"
#include "visatec/features/response_peaks.hpp"

namespace visatec::features {

namespace {
void check(const HarrisOptions& p) {
  if (!(p.derivative_sigma > 0.0)) throw std::invalid_argument("harris: derivative_sigma must be positive");
  if (p.window == HarrisWindow::Gaussian && !(p.integration_sigma > 0.0))
    throw std::invalid_argument("harris: integration_sigma must be positive");
  if (p.window == HarrisWindow::Box && (p.window_size < 1 || p.window_size % 2 == 0))
    throw std::invalid_argument("harris: window_size must be odd and positive, got " + std::to_string(p.window_size));
}

cv::Mat integrate(const cv::Mat& product, const HarrisOptions& p) {
  cv::Mat out;
  if (p.window == HarrisWindow::Box) {
    cv::boxFilter(product, out, CV_64F, {p.window_size, p.window_size}, {-1, -1}, false, cv::BORDER_REFLECT_101);
  } else {
    const cv::Mat g = gaussian_derivative_correlation_kernel(p.integration_sigma, 0, 3.0);
    cv::sepFilter2D(product, out, CV_64F, g, g, {-1, -1}, 0.0, cv::BORDER_REFLECT_101);
  }
  return out;
}
}  // namespace

cv::Mat harris_response_from_gradients(const cv::Mat& ix, const cv::Mat& iy, const HarrisOptions& p) {
  check(p);
  if (ix.type() != CV_64FC1 || iy.type() != CV_64FC1 || ix.size() != iy.size())
    throw std::invalid_argument("harris_response_from_gradients: gradients must be CV_64FC1 of one size");
  const cv::Mat a = integrate(ix.mul(ix), p);
  const cv::Mat b = integrate(ix.mul(iy), p);
  const cv::Mat c = integrate(iy.mul(iy), p);
  cv::Mat response(ix.size(), CV_64F);
  for (int y = 0; y < response.rows; ++y) {
    const double* pa = a.ptr<double>(y);
    const double* pb = b.ptr<double>(y);
    const double* pc = c.ptr<double>(y);
    double* r = response.ptr<double>(y);
    for (int x = 0; x < response.cols; ++x) {
      const double trace = pa[x] + pc[x];
      r[x] = pa[x] * pc[x] - pb[x] * pb[x] - p.k * trace * trace;
    }
  }
  return response;
}

cv::Mat harris_response(const cv::Mat& image, const HarrisOptions& p) {
  check(p);
  const cv::Mat grey = to_grey_double(image, "harris");
  const cv::Mat g0 = gaussian_derivative_correlation_kernel(p.derivative_sigma, 0);
  const cv::Mat g1 = gaussian_derivative_correlation_kernel(p.derivative_sigma, 1);
  cv::Mat ix, iy;
  cv::sepFilter2D(grey, ix, CV_64F, g1, g0, {-1, -1}, 0.0, cv::BORDER_REFLECT_101);
  cv::sepFilter2D(grey, iy, CV_64F, g0, g1, {-1, -1}, 0.0, cv::BORDER_REFLECT_101);
  return harris_response_from_gradients(ix, iy, p);
}

Keypoints harris_corners(const cv::Mat& image, const HarrisOptions& p) {
  const cv::Mat response = harris_response(image, p);
  double max_response = 0.0;
  cv::minMaxLoc(response, nullptr, &max_response);
  Keypoints keypoints;
  if (!(max_response > 0.0)) return keypoints;  // a flat image has no corners
  const auto peaks = find_response_peaks(response, p.threshold * max_response, p.nms_radius,
                                         std::max(1, p.nms_radius), p.max_keypoints);
  keypoints.reserve(peaks.size());
  for (const auto& peak : peaks) {
    Keypoint k;
    k.position = p.subpixel ? refine_peak_quadratic(response, peak.pixel)
                            : cv::Point2d(peak.pixel.x, peak.pixel.y);
    k.response = peak.value;
    k.attributes = {{"derivative_sigma", p.derivative_sigma}, {"integration_sigma", p.integration_sigma}};
    keypoints.push_back(std::move(k));
  }
  return keypoints;
}

}  // namespace visatec::features
