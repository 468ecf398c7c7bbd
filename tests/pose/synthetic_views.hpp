#pragma once
// Labelled views without a renderer for the pose estimators' tests: a pattern
// of filled polygons of several grey levels (corners for Harris and the
// structure multivector) inside a disc around the image centre, on black, with
// made-up view labels; cMo puts the object's reference point on the optical
// axis, so it projects to the principal point.
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "visatec/knowledge/trainable_estimator.hpp"
#include "visatec/knowledge/view_grid.hpp"

namespace visatec::test {

inline cv::Mat polygon_pattern(int width, int height, std::uint64_t seed, int polygons = 7) {
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::RNG rng(seed);
  const cv::Point2d centre((width - 1) / 2.0, (height - 1) / 2.0);
  const double reach = 0.36 * std::min(width, height);
  for (int k = 0; k < polygons; ++k) {
    std::vector<cv::Point> corners;
    const int n = 3 + rng.uniform(0, 3);
    const double cx = centre.x + rng.uniform(-0.6, 0.6) * reach, cy = centre.y + rng.uniform(-0.6, 0.6) * reach;
    const double size = rng.uniform(0.2, 0.45) * reach, start = rng.uniform(0.0, 2 * M_PI);
    for (int i = 0; i < n; ++i) {
      const double a = start + 2 * M_PI * i / n + rng.uniform(-0.3, 0.3);
      corners.emplace_back(int(std::lround(cx + size * std::cos(a))), int(std::lround(cy + size * std::sin(a))));
    }
    const int grey = rng.uniform(60, 250);
    cv::fillConvexPoly(image, corners, cv::Scalar(grey, grey, grey), cv::LINE_AA);
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 0.7);
  return image;
}

inline knowledge::LabelledView synthetic_view(std::size_t id, double theta, double phi, int width, int height,
                                              std::uint64_t seed) {
  knowledge::LabelledView v;
  v.id = id;
  v.image = polygon_pattern(width, height, seed);
  v.camera = CameraModel::from_fov(width, height, 40.0 * M_PI / 180.0);
  v.label = {theta, phi, 0.0, 0.4};
  v.cMo = knowledge::half_sphere_view(v.label).inverse();
  return v;
}

inline cv::Point2d principal_point(const CameraModel& c) { return {c.cx(), c.cy()}; }

// `image` turned by alpha (radians, image x toward y) and scaled about `centre`.
inline cv::Mat turned(const cv::Mat& image, cv::Point2d centre, double alpha, double scale = 1.0) {
  // OpenCV's positive angle turns x toward -y on screen.
  const cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(float(centre.x), float(centre.y)), -alpha * 180.0 / M_PI, scale);
  cv::Mat out;
  cv::warpAffine(image, out, m, image.size(), cv::INTER_CUBIC, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return out;
}

}  // namespace visatec::test
