#pragma once
// CameraModel: pin-hole intrinsics with OpenCV's distortion model and, when
// known, the camera's pose in the world at capture time. Camera frame as
// OpenCV: x right, y down, z forward; pixel centres at integer coordinates, so a
// centred camera has cx = (width - 1) / 2.
#include <filesystem>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/pose.hpp"

namespace visatec {

struct CameraModel {
  int width = 0;
  int height = 0;
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  std::vector<double> distortion;  // k1 k2 p1 p2 [k3 ...]; empty: none
  std::optional<Pose> wMc;         // camera in world at capture

  double fx() const { return camera_matrix(0, 0); }
  double fy() const { return camera_matrix(1, 1); }
  double cx() const { return camera_matrix(0, 2); }
  double cy() const { return camera_matrix(1, 2); }

  // A centred camera with the given horizontal field of view (radians).
  static CameraModel from_fov(int width, int height, double horizontal_fov);
  // Pin-hole projection of a point in camera coordinates (no distortion).
  cv::Point2d project(const Eigen::Vector3d& point_in_camera) const;

  // OpenCV calibration YAML: image_width, image_height, camera_matrix,
  // distortion_coefficients. Throws std::runtime_error naming the file.
  static CameraModel read(const std::filesystem::path& file);
  void write(const std::filesystem::path& file) const;
};

}  // namespace visatec

VISATEC_VALUE_TYPE(visatec::CameraModel, "camera")
