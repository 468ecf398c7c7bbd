#pragma once
// Analytic test images for the tensor features: filled polygons of known geometry,
// anti-aliased by supersampling (pixel (x, y) covers [x - 0.5, x + 0.5] x [y - 0.5, y + 0.5]).
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

namespace visatec::features::test_scenes {

struct Polygon {
  std::vector<cv::Point2d> vertices;
  double intensity = 1.0;
};

// Crossing-number test, for any simple polygon.
inline bool inside(const std::vector<cv::Point2d>& polygon, cv::Point2d p) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const cv::Point2d& a = polygon[i];
    const cv::Point2d& b = polygon[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

// Polygons painted in order over the background; CV_32F intensities.
inline cv::Mat render(cv::Size size, double background, const std::vector<Polygon>& polygons, int supersampling = 8) {
  cv::Mat image(size, CV_32F);
  const double step = 1.0 / supersampling;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      double sum = 0.0;
      for (int sy = 0; sy < supersampling; ++sy)
        for (int sx = 0; sx < supersampling; ++sx) {
          const cv::Point2d p(x - 0.5 + (sx + 0.5) * step, y - 0.5 + (sy + 0.5) * step);
          double value = background;
          for (const Polygon& polygon : polygons)
            if (inside(polygon.vertices, p)) value = polygon.intensity;
          sum += value;
        }
      image.at<float>(y, x) = float(sum * step * step);
    }
  return image;
}

inline cv::Point2d unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

// A wedge (corner) with its vertex at `vertex`, arms at `first_arm` and `first_arm + opening`.
inline Polygon wedge(cv::Point2d vertex, double first_arm, double opening, double intensity = 1.0,
                     double length = 1000.0) {
  Polygon p;
  p.intensity = intensity;
  // Split in two triangles' worth of vertices so openings above 180 degrees stay simple.
  p.vertices = {vertex, vertex + length * unit(first_arm), vertex + length * unit(first_arm + 0.5 * opening),
                vertex + length * unit(first_arm + opening)};
  return p;
}

// A rotated, scaled copy of a point set: p' = centre + scale * R(angle) (p - centre) + shift.
inline cv::Point2d transform(cv::Point2d p, cv::Point2d centre, double angle, double scale, cv::Point2d shift = {}) {
  const cv::Point2d d = p - centre;
  return centre + shift +
         scale *
             cv::Point2d(std::cos(angle) * d.x - std::sin(angle) * d.y, std::sin(angle) * d.x + std::cos(angle) * d.y);
}

}  // namespace visatec::features::test_scenes
