#pragma once
// The training views of seed 6.1.2: the camera moves on the upper half-sphere
// around the object's reference point at a fixed distance and looks at it.
// A view is labelled by the seed's pose angles (4.2.2, fig. 4.6): theta, the
// angle of the viewing direction from the object's z axis (0: straight down),
// and phi, its azimuth about that axis from the object's x axis; roll turns the
// camera about its optical axis.
//
// The camera frame (OpenCV: x right, y down, z forward) of the view (theta, phi,
// roll = 0) is z = -n with n = (sin t cos p, sin t sin p, cos t) the direction
// from the reference point to the camera, y = e_theta = dn/dtheta (image down is
// world "down the sphere", so the object's z axis points up in the image) and
// x = y cross z = e_phi. At theta = 0 this frame is the limit of theta -> 0, so
// the views of the pole differ by an in-plane rotation of phi.
#include <string>
#include <vector>

#include "visatec/engine/formats/pose.hpp"

namespace visatec::knowledge {

struct ViewLabel {
  double theta = 0.0;     // radians
  double phi = 0.0;       // radians
  double roll = 0.0;      // radians, about the optical axis
  double distance = 0.4;  // metres from the reference point
};

// The seed's training grid (4.2.3): theta 0-40 deg, phi 0-180 deg, 10 deg steps.
// Both ends are included when the step reaches them.
struct ViewGrid {
  double theta_from = 0.0;                   // radians
  double theta_to = 40.0 * 3.14159265358979323846 / 180.0;
  double theta_step = 10.0 * 3.14159265358979323846 / 180.0;
  double phi_from = 0.0;
  double phi_to = 180.0 * 3.14159265358979323846 / 180.0;
  double phi_step = 10.0 * 3.14159265358979323846 / 180.0;
  double distance = 0.4;  // metres
  double roll = 0.0;      // radians
};

// The camera in the object's frame (oMc) for a view; the object's reference
// point is that frame's origin. wMc = wMo * oMc.
Pose half_sphere_view(const ViewLabel& view);

// from, from + step, ... up to `to` (included within a rounding tolerance):
// a grid's rows (theta) or columns (phi).
std::vector<double> grid_steps(double from, double to, double step);

// The unit vector from the object's reference point to the camera of a view.
Eigen::Vector3d view_direction(const ViewLabel& view);

// The views of a grid, theta in the outer loop, phi in the inner.
std::vector<ViewLabel> grid_views(const ViewGrid& grid);

// Why the grid cannot be trained ("" when it can): steps > 0, from <= to,
// theta within [0, 90] deg (the upper half-sphere), phi within 360 deg,
// distance > 0, at most 100000 views. `which` receives the offending field
// ("theta_step", "phi_to", ...).
std::string check_grid(const ViewGrid& grid, std::string* which = nullptr);
// "" or why `view` is no camera pose on the upper half-sphere (theta within
// [0, 90] deg, phi and roll finite, a positive distance); *which names the field.
std::string check_view_label(const ViewLabel& view, std::string* which = nullptr);

// Two labels name the same view (within 1e-9 rad / 1e-9 m).
bool same_view(const ViewLabel& a, const ViewLabel& b);

}  // namespace visatec::knowledge
