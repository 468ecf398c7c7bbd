#pragma once
// World (right-handed, z up, metres) to POV-Ray scene coordinates (left-handed,
// y up): scene = (x, z, y). Swapping y and z is a reflection, which turns the
// right-handed world into POV-Ray's left-handed frame without changing any
// geometry: objects authored in world coordinates are wrapped in
// `transform { VisatecWorld }` (that same swap), and the camera vectors are
// swapped here, so every ray, and so every image, is the one a right-handed
// pin-hole camera would see.
#include <Eigen/Core>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"

namespace visatec::sim {

inline Eigen::Vector3d world_to_scene(const Eigen::Vector3d& world) { return {world.x(), world.z(), world.y()}; }

// A POV-Ray perspective camera: the ray through the pixel whose centre is at
// OpenCV pixel (u, v) is direction + x0 * right + y0 * up with
// x0 = (u + 0.5) / W - 0.5 and y0 = 0.5 - (v + 0.5) / H (POV-Ray 3.7
// tracepixel.cpp). Matching that to K^-1 (u, v, 1) gives right = W a,
// up = -H b, direction = c + a (W - 1) / 2 + b (H - 1) / 2 with a, b, c the
// columns of K^-1: exact for any fx, fy, cx, cy and skew.
struct PovCamera {
  Eigen::Vector3d location;   // scene coordinates
  Eigen::Vector3d direction;  // not orthogonal to right/up for an off-centre principal point
  Eigen::Vector3d right;
  Eigen::Vector3d up;
};

// wMc: the camera in the world (OpenCV camera frame: x right, y down, z forward).
PovCamera pov_camera(const CameraModel& camera, const Pose& wMc);

}  // namespace visatec::sim
