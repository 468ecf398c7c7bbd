#pragma once
// Pose: a rigid transform as [x, y, z, rx, ry, rz]: translation in metres and a
// rotation vector (axis times angle, radians), as OpenCV's rvec/tvec and UR's
// p[...]. Name variables ViSP-style: wMt (tool in world), tMc (camera in tool),
// cMo (object in camera); composition reads left to right: wMc = wMt * tMc.
#include <array>
#include <string>

#include <Eigen/Geometry>

#include "visatec/engine/value.hpp"

namespace visatec {

struct Pose {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // metres
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();     // rotation vector, radians

  static Pose from_array(const std::array<double, 6>& xyz_rxyz);
  static Pose from_isometry(const Eigen::Isometry3d& transform);
  static Pose identity() { return {}; }
  std::array<double, 6> to_array() const;
  Eigen::Isometry3d to_isometry() const;
  Eigen::Matrix3d rotation_matrix() const;

  Pose operator*(const Pose& other) const;  // composition: this then other
  Pose inverse() const;
  Eigen::Vector3d transform(const Eigen::Vector3d& point) const;

  // "[x, y, z, rx, ry, rz]" with enough digits to round-trip.
  std::string to_string() const;
};

// Angle of the relative rotation between two poses, in radians.
double rotation_distance(const Pose& a, const Pose& b);
double translation_distance(const Pose& a, const Pose& b);

}  // namespace visatec

VISATEC_VALUE_TYPE(visatec::Pose, "pose")
