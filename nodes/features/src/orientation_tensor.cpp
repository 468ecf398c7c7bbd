#include "visatec/features/orientation_tensor.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace visatec::features {

int gaussian_radius(double sigma, double truncation) { return std::max(1, int(std::ceil(truncation * sigma))); }

cv::Mat gaussian_kernel(double sigma, int radius) {
  cv::Mat kernel(2 * radius + 1, 1, CV_32F);
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i) sum += std::exp(-0.5 * i * i / (sigma * sigma));
  for (int i = -radius; i <= radius; ++i)
    kernel.at<float>(i + radius) = float(std::exp(-0.5 * i * i / (sigma * sigma)) / sum);
  return kernel;
}

namespace {

// grey_float_image into `out` (reused when of the right size and type).
void grey_float_into(const cv::Mat& image, cv::Mat& out) {
  if (image.empty()) throw std::invalid_argument("grey_float_image: empty image");
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else if (image.channels() == 1)
    grey = image;
  else
    throw std::invalid_argument("grey_float_image: " + std::to_string(image.channels()) +
                                "-channel image (expected 1, 3 or 4 channels)");
  double scale = 1.0;
  if (grey.depth() == CV_8U) scale = 1.0 / 255.0;
  if (grey.depth() == CV_16U) scale = 1.0 / 65535.0;
  grey.convertTo(out, CV_32F, scale);
}

}  // namespace

cv::Mat grey_float_image(const cv::Mat& image) {
  cv::Mat out;
  grey_float_into(image, out);
  return out;
}

void orientation_tensor_planes(const cv::Mat& image, const OrientationTensorOptions& options,
                               OrientationTensorPlanes& planes) {
  if (!(options.derivative_sigma > 0.0) || !(options.integration_sigma >= 0.0))
    throw std::invalid_argument("orientation_tensor: derivative_sigma must be positive, integration_sigma >= 0");
  // A float grey image is used as it is; other images are converted into the reused buffer.
  const bool float_grey = !image.empty() && image.channels() == 1 && image.depth() == CV_32F;
  if (float_grey)
    planes.grey = image;
  else
    grey_float_into(image, planes.grey);

  // Derivative of Gaussian as a correlation kernel: k(x) = x g(x), scaled so that
  // a unit ramp gives derivative one.
  const int radius = gaussian_radius(options.derivative_sigma);
  const cv::Mat smooth = gaussian_kernel(options.derivative_sigma, radius);
  cv::Mat derivative(2 * radius + 1, 1, CV_32F);
  double moment = 0.0;
  for (int i = -radius; i <= radius; ++i) moment += double(i) * i * smooth.at<float>(i + radius);
  for (int i = -radius; i <= radius; ++i)
    derivative.at<float>(i + radius) = float(i * smooth.at<float>(i + radius) / moment);

  cv::sepFilter2D(planes.grey, planes.ix, CV_32F, derivative, smooth, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT_101);
  cv::sepFilter2D(planes.grey, planes.iy, CV_32F, smooth, derivative, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT_101);
  if (float_grey) planes.grey = cv::Mat();  // do not hold on to the caller's image

  cv::multiply(planes.ix, planes.ix, planes.abc[0]);
  cv::multiply(planes.ix, planes.iy, planes.abc[1]);
  cv::multiply(planes.iy, planes.iy, planes.abc[2]);
  if (options.integration_sigma == 0.0) return;  // the S22 window integrates anyway
  const int integration_radius = gaussian_radius(options.integration_sigma);
  const cv::Mat window = gaussian_kernel(options.integration_sigma, integration_radius);
  for (cv::Mat& plane : planes.abc)
    cv::sepFilter2D(plane, plane, CV_32F, window, window, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT_101);
}

cv::Mat orientation_tensor(const cv::Mat& image, const OrientationTensorOptions& options) {
  OrientationTensorPlanes planes;
  orientation_tensor_planes(image, options, planes);
  cv::Mat tensor;
  cv::merge(planes.abc.data(), 3, tensor);
  return tensor;
}

}  // namespace visatec::features
