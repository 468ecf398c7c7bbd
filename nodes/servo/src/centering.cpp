#include "visatec/servo/centering.hpp"

#include <cmath>
#include <stdexcept>

namespace visatec::servo {

Eigen::Vector3d intersect_plane(const CameraModel& camera, const cv::Point2d& pixel, double plane_z) {
  if (!camera.wMc) throw std::invalid_argument("centring needs the camera pose wMc in the camera model");
  const Eigen::Isometry3d wMc = camera.wMc->to_isometry();
  const Eigen::Vector3d ray_camera((pixel.x - camera.cx()) / camera.fx(), (pixel.y - camera.cy()) / camera.fy(), 1.0);
  const Eigen::Vector3d ray = wMc.linear() * ray_camera;
  const Eigen::Vector3d origin = wMc.translation();
  if (std::abs(ray.z()) < 1e-12 || (plane_z - origin.z()) / ray.z() <= 0)
    throw std::invalid_argument("the camera ray does not meet the object plane z = " + std::to_string(plane_z));
  return origin + ray * ((plane_z - origin.z()) / ray.z());
}

Eigen::Vector3d centering_translation(const CameraModel& camera, const cv::Point2d& pixel, double plane_z) {
  const Eigen::Vector3d object = intersect_plane(camera, pixel, plane_z);
  const Eigen::Vector3d axis = intersect_plane(camera, {camera.cx(), camera.cy()}, plane_z);
  return object - axis;
}

}  // namespace visatec::servo
