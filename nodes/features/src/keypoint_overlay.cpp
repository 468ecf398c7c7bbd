#include "visatec/features/keypoint_overlay.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace visatec::features {
namespace {
constexpr int kShift = 4;  // sub-pixel drawing: coordinates in 1/16 px
cv::Point fixed(cv::Point2d p) {
  return {int(std::lround(p.x * (1 << kShift))), int(std::lround(p.y * (1 << kShift)))};
}
cv::Mat bgr8(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("draw_keypoint_overlay: empty image");
  cv::Mat eight;
  const double scale = image.depth() == CV_8U                                 ? 1.0
                       : image.depth() == CV_16U                              ? 1.0 / 257.0
                       : (image.depth() == CV_32F || image.depth() == CV_64F) ? 255.0
                                                                              : 1.0;
  image.convertTo(eight, CV_8U, scale);
  cv::Mat out;
  if (eight.channels() == 1)
    cv::cvtColor(eight, out, cv::COLOR_GRAY2BGR);
  else if (eight.channels() == 3)
    out = eight.clone();
  else if (eight.channels() == 4)
    cv::cvtColor(eight, out, cv::COLOR_BGRA2BGR);
  else
    throw std::invalid_argument("draw_keypoint_overlay: " + std::to_string(image.channels()) + "-channel image");
  return out;
}
}  // namespace

cv::Mat draw_keypoint_overlay(const cv::Mat& image, const Keypoints& keypoints, const TensorDoublets* doublets,
                              const KeypointOverlayOptions& style) {
  cv::Mat out = bgr8(image);
  const cv::Scalar doublet_colour(0, 255, 255), point_colour(0, 255, 0);
  const cv::Scalar line_colours[2] = {cv::Scalar(0, 0, 255), cv::Scalar(255, 64, 0)};
  if (doublets)
    for (const TensorDoublet& d : *doublets)
      cv::line(out, fixed(d.first_position), fixed(d.second_position), doublet_colour, style.thickness, cv::LINE_AA,
               kShift);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Keypoint& k : keypoints) {
    if (!std::isfinite(k.position.x) || !std::isfinite(k.position.y)) continue;
    for (int n = 0; n < 2; ++n) {
      const double angle = k.attribute("line" + std::to_string(n) + "_direction", nan);
      if (!std::isfinite(angle)) continue;
      const cv::Point2d end = k.position + style.line_length * cv::Point2d(std::cos(angle), std::sin(angle));
      cv::line(out, fixed(k.position), fixed(end), line_colours[n], style.thickness, cv::LINE_AA, kShift);
      if (!style.covariance) continue;
      const std::string p = "line" + std::to_string(n) + "_";
      const cv::Point2d centre(k.attribute(p + "centre_x", nan), k.attribute(p + "centre_y", nan));
      const cv::Matx22d c(k.attribute(p + "covariance_xx", nan), k.attribute(p + "covariance_xy", nan),
                          k.attribute(p + "covariance_xy", nan), k.attribute(p + "covariance_yy", nan));
      if (!std::isfinite(centre.x) || !std::isfinite(centre.y) || !std::isfinite(c(0, 0) + c(0, 1) + c(1, 1))) continue;
      // Eigen decomposition of the symmetric 2x2 covariance.
      const double mean = 0.5 * (c(0, 0) + c(1, 1));
      const double spread = std::hypot(0.5 * (c(0, 0) - c(1, 1)), c(0, 1));
      const double major = std::sqrt(std::max(0.0, mean + spread)), minor = std::sqrt(std::max(0.0, mean - spread));
      const double tilt = 0.5 * std::atan2(2.0 * c(0, 1), c(0, 0) - c(1, 1)) * 180.0 / CV_PI;
      cv::ellipse(out, fixed(centre),
                  cv::Size(int(std::lround(major * (1 << kShift))), int(std::lround(minor * (1 << kShift)))), tilt, 0,
                  360, line_colours[n], style.thickness, cv::LINE_AA, kShift);
    }
    cv::circle(out, fixed(k.position), int(std::lround(style.radius * (1 << kShift))), point_colour, style.thickness,
               cv::LINE_AA, kShift);
  }
  return out;
}

}  // namespace visatec::features
