#include "visatec/pose/moments_2d.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace visatec::pose {

ObjectEstimate2D estimate_object_moments(const cv::Mat& image, const Moments2DOptions& options) {
  if (image.empty()) throw std::invalid_argument("pose.Moments2D: empty image");
  cv::Mat grey = image;
  if (grey.channels() == 3) cv::cvtColor(grey, grey, cv::COLOR_BGR2GRAY);
  else if (grey.channels() == 4) cv::cvtColor(grey, grey, cv::COLOR_BGRA2GRAY);
  else if (grey.channels() != 1)
    throw std::invalid_argument("pose.Moments2D: expected 1, 3 or 4 channels, got " + std::to_string(grey.channels()));
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);

  cv::Mat binary;
  double level = options.threshold;
  if (level < 0) {
    cv::Mat ignored;
    level = std::max(options.minimum_threshold, cv::threshold(grey, ignored, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU));
  }
  cv::threshold(grey, binary, level, 255, cv::THRESH_BINARY);

  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
  int best = -1;
  double best_area = 0;
  const double maximum_area = options.maximum_area_fraction * double(grey.total());
  for (int i = 1; i < count; ++i) {
    const double area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area >= options.minimum_area && area <= maximum_area && area > best_area) {
      best = i;
      best_area = area;
    }
  }
  ObjectEstimate2D estimate;
  if (best < 0) return estimate;

  // Grey-value weighted moments of the blob: sub-pixel, and robust to the
  // anti-aliased rim that a binary mask would cut.
  cv::Mat blob = (labels == best);
  cv::Moments m = cv::moments(grey & blob, false);
  if (m.m00 <= 0) return estimate;
  estimate.found = true;
  estimate.position = {m.m10 / m.m00, m.m01 / m.m00};
  estimate.angle = 0.5 * std::atan2(2 * m.mu11, m.mu20 - m.mu02);
  estimate.area = best_area;
  const int x = stats.at<int>(best, cv::CC_STAT_LEFT), y = stats.at<int>(best, cv::CC_STAT_TOP);
  const int w = stats.at<int>(best, cv::CC_STAT_WIDTH), h = stats.at<int>(best, cv::CC_STAT_HEIGHT);
  const bool touches = x <= 0 || y <= 0 || x + w >= grey.cols || y + h >= grey.rows;
  estimate.confidence = touches ? 0.3 : 1.0;
  return estimate;
}

}  // namespace visatec::pose
