#include <catch2/catch.hpp>

#include <cmath>

#include "visatec/knowledge/view_coordinates.hpp"
#include "visatec/knowledge/view_grid.hpp"

using namespace visatec;
using namespace visatec::knowledge;

namespace {
constexpr double kDegree = M_PI / 180.0;
const CameraModel kCamera = CameraModel::from_fov(320, 240, 40 * kDegree);
}  // namespace

TEST_CASE("a centred half-sphere view has its own angles, no in-plane rotation and the image centre") {
  ViewLabel label;
  label.theta = 25 * kDegree;
  label.phi = 70 * kDegree;
  label.distance = 0.37;
  const Pose cMo = half_sphere_view(label).inverse();
  const ViewCoordinates view = view_from_cMo(cMo, kCamera);
  CHECK(view.theta == Approx(25 * kDegree).margin(1e-12));
  CHECK(view.phi == Approx(70 * kDegree).margin(1e-12));
  CHECK(view.alpha == Approx(0).margin(1e-12));
  CHECK(view.u == Approx(kCamera.cx()).margin(1e-9));
  CHECK(view.v == Approx(kCamera.cy()).margin(1e-9));
  CHECK(view.depth == Approx(0.37).margin(1e-12));
  CHECK(rotation_distance(cMo_from_view(view, kCamera), cMo) < 1e-12);
}

TEST_CASE("a roll of the camera is an in-plane rotation of the opposite sign") {
  ViewLabel label;
  label.theta = 30 * kDegree;
  label.phi = -100 * kDegree;
  label.roll = 12 * kDegree;
  const ViewCoordinates view = view_from_cMo(half_sphere_view(label).inverse(), kCamera);
  CHECK(view.alpha == Approx(-12 * kDegree).margin(1e-12));
  CHECK(view.phi == Approx(-100 * kDegree).margin(1e-12));
}

TEST_CASE("view coordinates and cMo are inverse to each other off the pole") {
  for (double theta : {3.0, 20.0, 45.0, 80.0})
    for (double phi : {-170.0, -30.0, 0.0, 95.0, 180.0})
      for (double alpha : {-150.0, 0.0, 33.0}) {
        ViewCoordinates in;
        in.theta = theta * kDegree;
        in.phi = phi * kDegree;
        in.alpha = alpha * kDegree;
        in.u = 40 + theta;
        in.v = 200 - phi / 2;
        in.depth = 0.2 + theta / 100;
        const Pose cMo = cMo_from_view(in, kCamera);
        const ViewCoordinates out = view_from_cMo(cMo, kCamera);
        CAPTURE(theta, phi, alpha);
        CHECK(out.theta == Approx(in.theta).margin(1e-9));
        CHECK(std::remainder(out.phi - in.phi, 2 * M_PI) == Approx(0).margin(1e-9));
        CHECK(std::remainder(out.alpha - in.alpha, 2 * M_PI) == Approx(0).margin(1e-9));
        CHECK(out.u == Approx(in.u).margin(1e-9));
        CHECK(out.v == Approx(in.v).margin(1e-9));
        CHECK(out.depth == Approx(in.depth).margin(1e-12));
        // The reference point projects to (u, v).
        CHECK(kCamera.fx() * cMo.translation.x() / cMo.translation.z() + kCamera.cx() == Approx(in.u));
      }
}

TEST_CASE("at the pole phi and alpha are one rotation: phi 0 carries none of it") {
  ViewCoordinates in;
  in.theta = 0;
  in.phi = 40 * kDegree;
  in.alpha = 10 * kDegree;
  in.u = kCamera.cx();
  in.v = kCamera.cy();
  const Pose cMo = cMo_from_view(in, kCamera);
  const ViewCoordinates out = view_from_cMo(cMo, kCamera);
  CHECK(out.theta == Approx(0).margin(1e-7));
  CHECK(out.phi == 0.0);
  CHECK(rotation_distance(cMo_from_view(out, kCamera), cMo) < 1e-7);
}

TEST_CASE("set_view_labels writes a hypothesis's labels from its cMo and keeps the rest") {
  ViewCoordinates in;
  in.theta = 25 * kDegree;
  in.phi = 60 * kDegree;
  in.alpha = -20 * kDegree;
  in.u = 100;
  in.v = 70;
  in.depth = 0.35;
  ObjectHypothesis h;
  h.cMo = cMo_from_view(in, kCamera);
  h.scale = 1.3;
  h.confidence = 0.6;
  set_view_labels(h, kCamera);
  CHECK(h.theta == Approx(in.theta));
  CHECK(h.phi == Approx(in.phi));
  CHECK(h.alpha == Approx(in.alpha));
  CHECK(h.u == Approx(100));
  CHECK(h.v == Approx(70));
  CHECK(h.scale == 1.3);
  CHECK(h.confidence == 0.6);
}
