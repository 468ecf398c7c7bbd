#pragma once
// Centring an object in the image by a camera translation (seed 6.1.3, states
// 2 and 4): the camera keeps its orientation and moves so that the ray through
// the principal point meets the object where the ray through its pixel meets
// it now. For an object on a known plane this is exact in one step.
#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "visatec/engine/formats/camera_model.hpp"

namespace visatec::servo {

// World translation of the camera that centres `pixel`, for an object on the
// plane z = plane_z. Needs camera.wMc; throws std::invalid_argument when it is
// missing or a ray misses the plane (camera looking away from it).
Eigen::Vector3d centering_translation(const CameraModel& camera, const cv::Point2d& pixel, double plane_z);

// Where the ray through `pixel` meets the plane z = plane_z (world frame).
Eigen::Vector3d intersect_plane(const CameraModel& camera, const cv::Point2d& pixel, double plane_z);

}  // namespace visatec::servo
