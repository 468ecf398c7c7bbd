#include <catch2/catch.hpp>

#include <cmath>

#include "visatec/knowledge/view_grid.hpp"

using namespace visatec;
using namespace visatec::knowledge;

namespace {
constexpr double kDegree = M_PI / 180.0;
}

TEST_CASE("the seed's grid: theta 0-40, phi 0-180 in 10 deg steps, 95 views") {
  const auto views = grid_views(ViewGrid{});
  REQUIRE(views.size() == 95);
  CHECK(views.front().theta == 0.0);
  CHECK(views.back().theta == Approx(40 * kDegree));
  CHECK(views.back().phi == Approx(180 * kDegree));
  CHECK(views[1].phi == Approx(10 * kDegree));  // phi runs inside theta
}

TEST_CASE("every grid camera is at the distance and looks at the reference point, upright") {
  ViewGrid grid;
  grid.distance = 0.37;
  grid.theta_to = 90 * kDegree;
  grid.phi_from = -170 * kDegree;
  grid.phi_to = 180 * kDegree;
  grid.phi_step = 30 * kDegree;
  for (const ViewLabel& label : grid_views(grid)) {
    const Eigen::Isometry3d oMc = half_sphere_view(label).to_isometry();
    const Eigen::Vector3d c = oMc.translation();
    const Eigen::Matrix3d R = oMc.rotation();
    INFO("theta " << label.theta / kDegree << " phi " << label.phi / kDegree);
    CHECK(c.norm() == Approx(0.37).epsilon(1e-12));
    // The position on the sphere: theta from the z axis, phi from x.
    CHECK(std::acos(c.z() / c.norm()) == Approx(label.theta).margin(1e-9));
    if (label.theta > 1e-6) CHECK(std::remainder(std::atan2(c.y(), c.x()) - label.phi, 2 * M_PI) == Approx(0).margin(1e-9));
    // The optical axis hits the reference point: it projects onto the image centre.
    const Eigen::Vector3d reference_in_camera = oMc.inverse() * Eigen::Vector3d::Zero();
    CHECK(reference_in_camera.x() == Approx(0).margin(1e-12));
    CHECK(reference_in_camera.y() == Approx(0).margin(1e-12));
    CHECK(reference_in_camera.z() == Approx(0.37).epsilon(1e-12));
    CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(R.determinant() == Approx(1));
    // Upright: the object's z axis points up in the image (image y is down).
    if (label.theta > 1e-6) CHECK(R.col(1).z() < 0);
    // Image x is horizontal (no roll).
    CHECK(R.col(0).z() == Approx(0).margin(1e-12));
  }
}

TEST_CASE("at the pole phi turns the view about the optical axis, roll does the same everywhere") {
  const Eigen::Matrix3d a = half_sphere_view({0, 0, 0, 0.4}).rotation_matrix();
  const Eigen::Matrix3d b = half_sphere_view({0, 0.7, 0, 0.4}).rotation_matrix();
  const Eigen::AngleAxisd relative(a.transpose() * b);
  CHECK(relative.angle() == Approx(0.7));
  CHECK(std::abs(relative.axis().z()) == Approx(1));
  const Eigen::Matrix3d rolled = half_sphere_view({0.5, 0.3, 0.2, 0.4}).rotation_matrix();
  const Eigen::Matrix3d plain = half_sphere_view({0.5, 0.3, 0.0, 0.4}).rotation_matrix();
  const Eigen::AngleAxisd roll(plain.transpose() * rolled);
  CHECK(roll.angle() == Approx(0.2));
  CHECK(roll.axis().z() == Approx(1));
}

TEST_CASE("bad grids are refused with the field at fault") {
  std::string which;
  ViewGrid g;
  g.theta_step = 0;
  CHECK(check_grid(g, &which) == "must be greater than 0");
  CHECK(which == "theta_step");
  g = {};
  g.theta_to = 100 * kDegree;
  CHECK(!check_grid(g, &which).empty());
  CHECK(which == "theta_to");
  g = {};
  g.phi_from = 1;
  g.phi_to = 0.5;
  CHECK(check_grid(g, &which) == "must be at least phi_from");
  CHECK(which == "phi_to");
  g = {};
  g.distance = -1;
  CHECK(!check_grid(g, &which).empty());
  CHECK(which == "distance");
  g = {};
  g.phi_step = 1e-6;
  CHECK(check_grid(g, &which).find("at most 100000") != std::string::npos);
  CHECK(grid_views(g).empty());
  CHECK(check_grid(ViewGrid{}).empty());
}
