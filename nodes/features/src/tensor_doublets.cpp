#include "visatec/features/tensor_doublets.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

namespace visatec::features {
namespace {
double signed_angle(cv::Vec2d from, cv::Vec2d to) {
  return std::atan2(from[0] * to[1] - from[1] * to[0], from.dot(to));
}
}  // namespace

cv::Vec2d feature_bisector(const SceneTensorFeature& feature) {
  const cv::Vec2d sum = feature.lines[0].direction + feature.lines[1].direction;
  const double length = cv::norm(sum);
  if (length > 1e-6) return sum / length;
  return cv::Vec2d(-feature.lines[0].direction[1], feature.lines[0].direction[0]);
}

TensorDoublet make_doublet(const SceneTensorFeatures& features, int first, int second) {
  const SceneTensorFeature& a = features.at(std::size_t(first));
  const SceneTensorFeature& b = features.at(std::size_t(second));
  TensorDoublet d;
  d.first = first;
  d.second = second;
  d.first_position = a.position;
  d.second_position = b.position;
  const cv::Vec2d towards(b.position.x - a.position.x, b.position.y - a.position.y);
  d.gamma = cv::norm(towards);
  d.phi = std::atan2(towards[1], towards[0]);
  d.alpha1 = a.opening_angle();
  d.alpha2 = b.opening_angle();
  d.beta1 = signed_angle(towards, feature_bisector(a));
  d.beta2 = signed_angle(-towards, feature_bisector(b));
  return d;
}

TensorDoublets tensor_doublets(const SceneTensorFeatures& features, const TensorDoubletOptions& options) {
  if (options.neighbours < 1) throw std::invalid_argument("tensor_doublets: neighbours must be at least 1");
  if (!(options.min_distance >= 0.0 && options.max_distance > options.min_distance))
    throw std::invalid_argument("tensor_doublets: need 0 <= min_distance < max_distance");
  std::set<std::pair<int, int>> pairs;
  TensorDoublets doublets;
  const int count = int(features.size());
  for (int i = 0; i < count; ++i) {
    std::vector<std::pair<double, int>> candidates;
    for (int j = 0; j < count; ++j) {
      if (j == i) continue;
      const cv::Point2d d = features[std::size_t(j)].position - features[std::size_t(i)].position;
      const double distance = std::hypot(d.x, d.y);
      if (distance >= options.min_distance && distance <= options.max_distance) candidates.push_back({distance, j});
    }
    std::sort(candidates.begin(), candidates.end());
    if (int(candidates.size()) > options.neighbours) candidates.resize(std::size_t(options.neighbours));
    for (const auto& [distance, j] : candidates) {
      const std::pair<int, int> key(std::min(i, j), std::max(i, j));
      if (!pairs.insert(key).second) continue;
      doublets.push_back(make_doublet(features, key.first, key.second));
    }
  }
  return doublets;
}

}  // namespace visatec::features
