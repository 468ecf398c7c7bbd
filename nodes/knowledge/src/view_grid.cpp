#include "visatec/knowledge/view_grid.hpp"

#include <cmath>

namespace visatec::knowledge {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::vector<double> grid_steps(double from, double to, double step) {
  std::vector<double> values;
  const auto count = static_cast<long long>(std::floor((to - from) / step + 1e-9)) + 1;
  for (long long i = 0; i < count; ++i) values.push_back(from + double(i) * step);
  return values;
}

Eigen::Vector3d view_direction(const ViewLabel& view) {
  return {std::sin(view.theta) * std::cos(view.phi), std::sin(view.theta) * std::sin(view.phi), std::cos(view.theta)};
}

Pose half_sphere_view(const ViewLabel& view) {
  const double st = std::sin(view.theta), ct = std::cos(view.theta);
  const double sp = std::sin(view.phi), cp = std::cos(view.phi);
  const Eigen::Vector3d n(st * cp, st * sp, ct);
  const Eigen::Vector3d y(ct * cp, ct * sp, -st);  // e_theta
  const Eigen::Vector3d z = -n;
  const Eigen::Vector3d x = y.cross(z);             // e_phi
  Eigen::Matrix3d rotation;
  rotation.col(0) = x;
  rotation.col(1) = y;
  rotation.col(2) = z;
  rotation = rotation * Eigen::AngleAxisd(view.roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d oMc = Eigen::Isometry3d::Identity();
  oMc.linear() = rotation;
  oMc.translation() = view.distance * n;
  return Pose::from_isometry(oMc);
}

std::vector<ViewLabel> grid_views(const ViewGrid& grid) {
  std::vector<ViewLabel> views;
  if (!check_grid(grid).empty()) return views;
  for (double theta : grid_steps(grid.theta_from, grid.theta_to, grid.theta_step))
    for (double phi : grid_steps(grid.phi_from, grid.phi_to, grid.phi_step))
      views.push_back({theta, phi, grid.roll, grid.distance});
  return views;
}

std::string check_grid(const ViewGrid& g, std::string* which) {
  auto fail = [which](const char* field, std::string why) {
    if (which) *which = field;
    return why;
  };
  const double degree = kPi / 180.0;
  if (!(g.theta_step > 0)) return fail("theta_step", "must be greater than 0");
  if (!(g.phi_step > 0)) return fail("phi_step", "must be greater than 0");
  if (!(g.theta_from >= 0)) return fail("theta_from", "must be at least 0 deg (the upper half-sphere)");
  if (!(g.theta_to <= 90 * degree + 1e-12)) return fail("theta_to", "must be at most 90 deg (the upper half-sphere)");
  if (!(g.theta_from <= g.theta_to)) return fail("theta_to", "must be at least theta_from");
  if (!(g.phi_from <= g.phi_to)) return fail("phi_to", "must be at least phi_from");
  if (!(g.phi_to - g.phi_from < 360 * degree)) return fail("phi_to", "phi must span less than 360 deg");
  if (!(g.distance > 0)) return fail("distance", "must be greater than 0");
  const double count = (std::floor((g.theta_to - g.theta_from) / g.theta_step + 1e-9) + 1) *
                       (std::floor((g.phi_to - g.phi_from) / g.phi_step + 1e-9) + 1);
  if (count > 100000) return fail("theta_step", "the grid has " + std::to_string((long long)count) + " views (at most 100000)");
  return "";
}

std::string check_view_label(const ViewLabel& v, std::string* which) {
  auto fail = [which](const char* field, std::string why) {
    if (which) *which = field;
    return why;
  };
  if (!(v.theta >= 0 && v.theta <= kPi / 2 + 1e-12)) return fail("theta", "must be within [0, 90] deg (the upper half-sphere)");
  if (!std::isfinite(v.phi)) return fail("phi", "is not a finite number");
  if (!std::isfinite(v.roll)) return fail("roll", "is not a finite number");
  if (!(v.distance > 0 && std::isfinite(v.distance))) return fail("distance", "must be a positive number");
  return "";
}

bool same_view(const ViewLabel& a, const ViewLabel& b) {
  return std::abs(a.theta - b.theta) < 1e-9 && std::abs(a.phi - b.phi) < 1e-9 && std::abs(a.roll - b.roll) < 1e-9 &&
         std::abs(a.distance - b.distance) < 1e-9;
}

}  // namespace visatec::knowledge
