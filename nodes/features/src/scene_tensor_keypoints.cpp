#include <string>

#include "visatec/features/scene_tensor.hpp"

namespace visatec::features {

Keypoints to_keypoints(const SceneTensorFeatures& features) {
  Keypoints keypoints;
  keypoints.reserve(features.size());
  for (const SceneTensorFeature& f : features) {
    Keypoint k;
    k.position = f.position;
    k.response = f.response;
    auto& a = k.attributes;
    a = {{"peak_x", f.peak.x},
         {"peak_y", f.peak.y},
         {"c1", f.rank.c1},
         {"c2", f.rank.c2},
         {"c3", f.rank.c3},
         {"tensor_norm", f.norm},
         {"opening_angle", f.opening_angle()}};
    for (int n = 0; n < 2; ++n) {
      const SceneTensorLine& line = f.lines[std::size_t(n)];
      const std::string p = "line" + std::to_string(n) + "_";
      a.emplace_back(p + "normal_x", line.normal[0]);
      a.emplace_back(p + "normal_y", line.normal[1]);
      a.emplace_back(p + "distance", line.distance);
      a.emplace_back(p + "direction", line.direction_angle());
      a.emplace_back(p + "centre_x", line.centre.x);
      a.emplace_back(p + "centre_y", line.centre.y);
      a.emplace_back(p + "covariance_xx", line.covariance(0, 0));
      a.emplace_back(p + "covariance_xy", line.covariance(0, 1));
      a.emplace_back(p + "covariance_yy", line.covariance(1, 1));
      a.emplace_back(p + "weight", line.weight);
    }
    keypoints.push_back(std::move(k));
  }
  return keypoints;
}

}  // namespace visatec::features
