#include "visatec/engine/formats/pose.hpp"

#include <cstdio>

namespace visatec {

Pose Pose::from_array(const std::array<double, 6>& v) {
  Pose p;
  p.translation = {v[0], v[1], v[2]};
  p.rotation = {v[3], v[4], v[5]};
  return p;
}

Eigen::Matrix3d Pose::rotation_matrix() const {
  const double angle = rotation.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix();
}

Pose Pose::from_isometry(const Eigen::Isometry3d& transform) {
  Pose p;
  p.translation = transform.translation();
  Eigen::AngleAxisd aa(transform.rotation());
  p.rotation = aa.axis() * aa.angle();
  if (!p.rotation.allFinite()) p.rotation.setZero();
  return p;
}

Eigen::Isometry3d Pose::to_isometry() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation_matrix();
  t.translation() = translation;
  return t;
}

std::array<double, 6> Pose::to_array() const {
  return {translation.x(), translation.y(), translation.z(), rotation.x(), rotation.y(), rotation.z()};
}

Pose Pose::operator*(const Pose& other) const { return from_isometry(to_isometry() * other.to_isometry()); }
Pose Pose::inverse() const { return from_isometry(to_isometry().inverse()); }
Eigen::Vector3d Pose::transform(const Eigen::Vector3d& point) const { return to_isometry() * point; }

std::string Pose::to_string() const {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "[%.9g, %.9g, %.9g, %.9g, %.9g, %.9g]", translation.x(), translation.y(),
                translation.z(), rotation.x(), rotation.y(), rotation.z());
  return buffer;
}

double rotation_distance(const Pose& a, const Pose& b) {
  Eigen::AngleAxisd relative(a.rotation_matrix().transpose() * b.rotation_matrix());
  return std::abs(relative.angle());
}

double translation_distance(const Pose& a, const Pose& b) { return (a.translation - b.translation).norm(); }

}  // namespace visatec
