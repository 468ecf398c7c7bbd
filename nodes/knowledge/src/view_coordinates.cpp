#include "visatec/knowledge/view_coordinates.hpp"

#include <cmath>

#include "visatec/knowledge/view_grid.hpp"

namespace visatec::knowledge {

Eigen::Matrix3d rotation_onto(const Eigen::Vector3d& direction) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), direction.normalized()).toRotationMatrix();
}

namespace {

Eigen::Vector3d ray_through(double u, double v, const CameraModel& camera) {
  return {(u - camera.cx()) / camera.fx(), (v - camera.cy()) / camera.fy(), 1.0};
}

// cRo of the centred half-sphere view (theta, phi, roll 0).
Eigen::Matrix3d centred_view_rotation(double theta, double phi) {
  ViewLabel label;
  label.theta = theta;
  label.phi = phi;
  return half_sphere_view(label).rotation_matrix().transpose();
}

}  // namespace

Pose cMo_from_view(const ViewCoordinates& view, const CameraModel& camera) {
  const Eigen::Vector3d ray = ray_through(view.u, view.v, camera);
  Eigen::Isometry3d cMo = Eigen::Isometry3d::Identity();
  cMo.linear() = rotation_onto(ray) * Eigen::AngleAxisd(view.alpha, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                 centred_view_rotation(view.theta, view.phi);
  cMo.translation() = view.depth * ray;
  return Pose::from_isometry(cMo);
}

ViewCoordinates view_from_cMo(const Pose& cMo, const CameraModel& camera) {
  ViewCoordinates view;
  const Eigen::Vector3d t = cMo.translation;
  view.depth = t.z();
  const Eigen::Vector3d ray = t / t.z();
  view.u = camera.fx() * ray.x() + camera.cx();
  view.v = camera.fy() * ray.y() + camera.cy();
  // centred = Rz(alpha) * cRo(theta, phi); its inverse's z column is -n.
  const Eigen::Matrix3d centred = rotation_onto(ray).transpose() * cMo.rotation_matrix();
  const Eigen::Vector3d n = -(centred.transpose() * Eigen::Vector3d::UnitZ());
  view.theta = std::acos(std::clamp(n.z(), -1.0, 1.0));
  view.phi = std::hypot(n.x(), n.y()) < 1e-12 ? 0.0 : std::atan2(n.y(), n.x());
  const Eigen::Matrix3d in_plane = centred * centred_view_rotation(view.theta, view.phi).transpose();
  view.alpha = std::atan2(in_plane(1, 0), in_plane(0, 0));
  return view;
}

void set_view_labels(ObjectHypothesis& h, const CameraModel& camera) {
  const ViewCoordinates view = view_from_cMo(h.cMo, camera);
  h.theta = view.theta;
  h.phi = view.phi;
  h.alpha = view.alpha;
  h.u = view.u;
  h.v = view.v;
}

}  // namespace visatec::knowledge
