#pragma once
// A pose cMo in the seed's view coordinates (4.2.2, fig. 4.6), the space the
// pose estimators vote in and multi-cue integration clusters in: the pose
// angles theta and phi of the viewing direction on the object's half-sphere
// (view_grid.hpp), the rotation alpha about the optical axis against the
// half-sphere view (theta, phi, roll 0), the image position (u, v) of the
// object's reference point and its depth (camera z, metres).
//
//   cMo.rotation    = onto(ray) * Rz(alpha) * inverse(half_sphere_view(theta, phi)).rotation
//   cMo.translation = depth * ray,   ray = ((u - cx) / fx, (v - cy) / fy, 1)
//
// onto(ray) is the shortest rotation taking the optical axis to the ray, so an
// object seen off-centre keeps its view angles. At the pole (theta = 0) phi and
// alpha turn the same way; view_from_cMo then returns phi = 0 and puts the
// whole in-plane rotation into alpha.
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/formats/pose.hpp"

namespace visatec::knowledge {

struct ViewCoordinates {
  double theta = 0.0;  // radians
  double phi = 0.0;    // radians, in (-pi, pi]
  double alpha = 0.0;  // radians, in (-pi, pi]
  double u = 0.0;      // pixels
  double v = 0.0;
  double depth = 0.4;  // metres, > 0
};

Pose cMo_from_view(const ViewCoordinates& view, const CameraModel& camera);
// The inverse of cMo_from_view; the object must be in front of the camera.
ViewCoordinates view_from_cMo(const Pose& cMo, const CameraModel& camera);

// A hypothesis's view labels (theta, phi, alpha, u, v) recomputed from its cMo
// (after it was moved or fused); its scale and confidence stay.
void set_view_labels(ObjectHypothesis& hypothesis, const CameraModel& camera);

// The shortest rotation taking the optical axis (z) to `direction`.
Eigen::Matrix3d rotation_onto(const Eigen::Vector3d& direction);

}  // namespace visatec::knowledge
