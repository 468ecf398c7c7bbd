#pragma once
// Shared helpers of the sim tests: scene paths and camera poses.
#include <cmath>
#include <filesystem>
#include <random>

#include <Eigen/Geometry>

#include "visatec/engine/formats/pose.hpp"

namespace visatec::sim::testing {

inline std::filesystem::path scene_path(const std::string& name) {
  return std::filesystem::path(VISATEC_SOURCE_DIR) / "sim" / "scenes" / name;
}

// A camera at `eye` looking at `target` (OpenCV frame: z forward), with the
// image x axis rotated by `roll` about the optical axis.
inline Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double roll = 0.0) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  Eigen::Vector3d x = (helper - helper.dot(z) * z).normalized();
  Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  R = R * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = eye;
  return Pose::from_isometry(T);
}

}  // namespace visatec::sim::testing
