// The point-line pose in twist coordinates: rays made by a known pose bring
// the solver back to it from a start 10 deg and 2 cm away.
#include <catch2/catch.hpp>

#include <random>

#include "silhouette_test_views.hpp"
#include "visatec/silhouette/point_line_pose.hpp"

using namespace visatec;
using namespace visatec::silhouette;

namespace {

std::vector<RayPointPair> rays_of(const Pose& cMo, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.07, 0.07);
  std::vector<RayPointPair> pairs;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d x(u(rng), 0.5 * u(rng), 0.02 + 0.25 * u(rng));
    const Eigen::Vector3d y = cMo.transform(x);
    pairs.push_back(ray_through(y / y.z(), x));
  }
  return pairs;
}

}  // namespace

TEST_CASE("the point-line solver recovers the pose of synthetic rays to 1e-6 from 10 deg and 2 cm away") {
  const Pose truth = test::silhouette_view(320, 240, 25, 70, 0.4).cMo;
  const auto pairs = rays_of(truth, 60, 3);
  for (const Eigen::Vector3d axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.8, 0.5)}) {
    const Pose start =
        test::perturbed(truth, 10 * test::kDegree, axis, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.02, 0, 0));
    REQUIRE(rotation_distance(start, truth) == Approx(10 * test::kDegree));
    const PointLineResult r = solve_point_line_pose(pairs, start);
    CHECK(rotation_distance(r.cMo, truth) < 1e-6);
    CHECK(translation_distance(r.cMo, truth) < 1e-6);
    CHECK(r.rms < 1e-9);
  }
}

TEST_CASE("the point-line distance is zero on the ray and grows with the offset across it") {
  const Pose cMo = Pose::from_array({0.01, -0.02, 0.4, 0.1, 0.2, -0.3});
  const Eigen::Vector3d x(0.03, 0.01, 0.02);
  const Eigen::Vector3d y = cMo.transform(x);
  RayPointPair pair = ray_through(y / y.z(), x);
  CHECK(point_line_distance(pair, cMo) < 1e-12);
  // Moved 1 mm across the ray (the ray is nearly the optical axis here).
  const Eigen::Vector3d across = pair.direction.cross(Eigen::Vector3d::UnitX()).normalized();
  Pose shifted = cMo;
  shifted.translation += 0.001 * across;
  CHECK(point_line_distance(pair, shifted) == Approx(0.001).epsilon(1e-9));
}

TEST_CASE("a pose seen along the solution's rays is a fixed point: the solver does not move it") {
  const Pose truth = Pose::from_array({-0.03, 0.02, 0.5, 0.4, -0.2, 0.1});
  const PointLineResult r = solve_point_line_pose(rays_of(truth, 20, 5), truth);
  CHECK(rotation_distance(r.cMo, truth) < 1e-12);
  CHECK(translation_distance(r.cMo, truth) < 1e-12);
}
