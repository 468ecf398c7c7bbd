#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "visatec/pose/pose_errors.hpp"

using namespace visatec;
using namespace visatec::pose;

namespace {
Pose rotation_about(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& t = Eigen::Vector3d::Zero()) {
  Pose p;
  p.rotation = axis.normalized() * angle;
  p.translation = t;
  return p;
}
}  // namespace

TEST_CASE("error measures of known poses") {
  const Pose truth = rotation_about({0.3, -0.2, 0.9}, 0.8, {0.1, 0.2, 0.5});
  CHECK(angular_error(truth, truth) == Approx(0).margin(1e-7));
  CHECK(position_error(truth, truth) == 0);
  // 10 deg about the optical axis: all of it is roll.
  const Pose turned = rotation_about({0, 0, 1}, 10 * M_PI / 180) * truth;
  CHECK(angular_error(turned, truth) == Approx(10 * M_PI / 180));
  CHECK(roll_error(turned, truth) == Approx(10 * M_PI / 180));
  // 10 deg about the camera's x axis: no roll.
  const Pose tilted = rotation_about({1, 0, 0}, 10 * M_PI / 180) * truth;
  CHECK(angular_error(tilted, truth) == Approx(10 * M_PI / 180));
  CHECK(roll_error(tilted, truth) == Approx(0).margin(1e-9));
  // The quaternion's sign does not matter: a turn of 350 deg is 10 deg away.
  CHECK(angular_error(rotation_about({0, 1, 0}, 350 * M_PI / 180), Pose::identity()) == Approx(10 * M_PI / 180));
  Pose moved = truth;
  moved.translation += Eigen::Vector3d(0.003, -0.004, 0);
  CHECK(position_error(moved, truth) == Approx(0.005));
}

TEST_CASE("error measures are symmetric and invariant to a common change of frame") {
  std::mt19937 random(5);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 50; ++i) {
    const Pose a = rotation_about({n(random), n(random), n(random)}, std::abs(n(random)) * 2, {n(random), n(random), n(random)});
    const Pose b = rotation_about({n(random), n(random), n(random)}, std::abs(n(random)) * 2, {n(random), n(random), n(random)});
    const Pose world = rotation_about({n(random), n(random), n(random)}, 1.0, {n(random), n(random), n(random)});
    CHECK(angular_error(a, b) == Approx(angular_error(b, a)).margin(1e-9));
    CHECK(angular_error(a, b) == Approx(rotation_distance(a, b)).margin(1e-7));  // the engine's relative angle
    // wMo of both from the same camera: the angle is the same in the world.
    CHECK(angular_error(object_in_world(world, a), object_in_world(world, b)) == Approx(angular_error(a, b)).margin(1e-7));
    CHECK(position_error(object_in_world(world, a), object_in_world(world, b)) == Approx(position_error(a, b)));
    CHECK(roll_error(a, b) <= angular_error(a, b) + 1e-9);
    CHECK(roll_error(a, b) == Approx(roll_error(b, a)).margin(1e-9));
  }
}
