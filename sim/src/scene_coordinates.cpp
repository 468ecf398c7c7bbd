#include "visatec/sim/scene_coordinates.hpp"

#include <Eigen/Dense>

#include "visatec/sim/sim_error.hpp"

namespace visatec::sim {

PovCamera pov_camera(const CameraModel& camera, const Pose& wMc) {
  if (camera.width <= 0 || camera.height <= 0) throw SimError("pov_camera: image size must be positive");
  Eigen::Matrix3d K;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K(r, c) = camera.camera_matrix(r, c);
  if (!(K(0, 0) > 0 && K(1, 1) > 0) || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1 || K(1, 0) != 0)
    throw SimError("pov_camera: camera_matrix must be [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0");
  const Eigen::Matrix3d K_inverse = K.inverse();
  const Eigen::Vector3d a = K_inverse.col(0), b = K_inverse.col(1), c = K_inverse.col(2);
  const double W = camera.width, H = camera.height;
  // Camera-frame vectors, then into the world, then into scene coordinates.
  const Eigen::Vector3d right_c = W * a;
  const Eigen::Vector3d up_c = -H * b;
  const Eigen::Vector3d direction_c = c + a * (W - 1) / 2 + b * (H - 1) / 2;
  const Eigen::Matrix3d R = wMc.rotation_matrix();
  PovCamera result;
  result.location = world_to_scene(wMc.translation);
  result.right = world_to_scene(R * right_c);
  result.up = world_to_scene(R * up_c);
  result.direction = world_to_scene(R * direction_c);
  return result;
}

}  // namespace visatec::sim
