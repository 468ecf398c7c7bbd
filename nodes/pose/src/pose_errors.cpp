#include "visatec/pose/pose_errors.hpp"

#include <algorithm>
#include <cmath>

namespace visatec::pose {

Pose object_in_world(const Pose& wMc, const Pose& cMo) { return wMc * cMo; }

double position_error(const Pose& estimate, const Pose& truth) {
  return (estimate.translation - truth.translation).norm();
}

double angular_error(const Pose& estimate, const Pose& truth) {
  const Eigen::Quaterniond a(estimate.rotation_matrix()), b(truth.rotation_matrix());
  // |<a, b>|: q and -q are the same rotation.
  const double dot = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return 2.0 * std::acos(dot);
}

double roll_error(const Pose& estimate_cMo, const Pose& truth_cMo) {
  // In the camera frame: R_est = D * R_true, D the difference.
  const Eigen::Quaterniond d(estimate_cMo.rotation_matrix() * truth_cMo.rotation_matrix().transpose());
  // Twist about z: the quaternion's projection onto (w, z).
  const double w = d.w(), z = d.z();
  if (std::hypot(w, z) < 1e-15) return M_PI;  // a half turn about an axis in the image plane
  const double twist = 2.0 * std::atan2(std::abs(z), std::abs(w));
  return std::min(twist, 2 * M_PI - twist);
}

}  // namespace visatec::pose
