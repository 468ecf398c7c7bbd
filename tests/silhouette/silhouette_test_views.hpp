#pragma once
// Small rendered views of the sim objects on black velvet for the silhouette
// tests: the camera on the half-sphere around the object at the world origin.
#include <cmath>

#include <Eigen/Geometry>

#include "visatec/knowledge/sim_objects.hpp"
#include "visatec/knowledge/view_grid.hpp"
#include "visatec/sim/render.hpp"

namespace visatec::test {

constexpr double kDegree = M_PI / 180.0;

struct SilhouetteView {
  CameraModel camera;
  Pose cMo;  // the object at the world origin, in the camera
  Pose wMc;
};

inline SilhouetteView silhouette_view(int width, int height, double theta_deg, double phi_deg, double distance) {
  SilhouetteView v;
  v.camera = CameraModel::from_fov(width, height, 40.0 * kDegree);
  v.wMc = knowledge::half_sphere_view({theta_deg * kDegree, phi_deg * kDegree, 0.0, distance});
  v.camera.wMc = v.wMc;
  v.cMo = v.wMc.inverse();
  return v;
}

inline cv::Mat render_silhouette_view(const std::string& object, const SilhouetteView& view, int antialias = 0) {
  sim::RenderOptions options;
  options.antialias_depth = antialias;
  options.threads = 1;
  options.declarations = {{"Object", double(knowledge::find_sim_object(object)->id)}, {"Background", 1}};
  return sim::render(std::filesystem::path(VISATEC_SOURCE_DIR) / "sim/scenes/workplace.pov", view.camera, view.wMc,
                     options);
}

// cMo with the object turned by `angle` about `axis` (object frame) through
// `centre` and moved by `shift` (camera frame).
inline Pose perturbed(const Pose& cMo, double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& centre,
                      const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  turn.translation() = centre - turn.linear() * centre;
  Eigen::Isometry3d m = cMo.to_isometry() * turn;
  m.translation() += shift;
  return Pose::from_isometry(m);
}

}  // namespace visatec::test
