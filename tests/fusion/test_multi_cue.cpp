#include <catch2/catch.hpp>

#include <cmath>

#include "visatec/fusion/multi_cue.hpp"
#include "visatec/knowledge/view_coordinates.hpp"
#include "visatec/pose/pose_errors.hpp"

using namespace visatec;
using namespace visatec::fusion;

namespace {

constexpr double kDegree = M_PI / 180.0;
const CameraModel kCamera = CameraModel::from_fov(320, 240, 40 * kDegree);

ObjectHypothesis at(double theta_deg, double phi_deg, double alpha_deg, double u, double v, double depth,
                    double confidence, std::string algorithm = "tensor", std::string object = "power_socket") {
  knowledge::ViewCoordinates view;
  view.theta = theta_deg * kDegree;
  view.phi = phi_deg * kDegree;
  view.alpha = alpha_deg * kDegree;
  view.u = u;
  view.v = v;
  view.depth = depth;
  ObjectHypothesis h;
  h.object = std::move(object);
  h.algorithm = std::move(algorithm);
  h.cMo = knowledge::cMo_from_view(view, kCamera);
  h.theta = view.theta;
  h.phi = view.phi;
  h.alpha = view.alpha;
  h.u = u;
  h.v = v;
  h.confidence = confidence;
  return h;
}

Cue cue(std::vector<ObjectHypothesis> hypotheses, double weight = 1.0) {
  Cue c;
  c.hypotheses.ranked = std::move(hypotheses);
  c.weight = weight;
  return c;
}

}  // namespace

TEST_CASE("two similar second choices beat one lone first choice (seed fig. 4.20)") {
  const auto lone = at(20, 40, 0, 100, 80, 0.40, 0.9);
  const auto second_a = at(30, 120, 10, 200, 150, 0.35, 0.6);
  const auto second_b = at(30.5, 121, 10.5, 201, 150.5, 0.352, 0.6, "log_polar");
  const auto other = at(10, -60, 40, 60, 200, 0.5, 0.8, "log_polar");
  const ObjectHypotheses fused = integrate_cues({cue({lone, second_a}), cue({other, second_b})}, kCamera);
  REQUIRE(fused.ranked.size() == 3);
  const ObjectHypothesis& best = fused.ranked.front();
  CHECK(best.algorithm == "multi_cue");
  CHECK(best.theta == Approx(30.25 * kDegree).margin(0.1 * kDegree));
  CHECK(best.u == Approx(200.5).margin(0.1));
  // (0.6 + 0.6) of a possible 2, less the kernel's small loss between them.
  CHECK(best.confidence == Approx(0.6).margin(0.02));
  CHECK(best.confidence < 0.6);
  CHECK(fused.ranked[1].confidence == Approx(0.45).margin(1e-9));  // the lone 0.9 of 2
  CHECK(fused.ranked[2].confidence == Approx(0.4).margin(1e-9));
}

TEST_CASE("agreeing cues give their weighted mean, and full agreement a confidence of exactly 1") {
  const auto a = at(25, 30, 5, 160, 120, 0.40, 1.0);
  ObjectHypotheses fused = integrate_cues({cue({a}), cue({a}), cue({a})}, kCamera);
  REQUIRE(fused.ranked.size() == 1);
  CHECK(fused.ranked[0].confidence == Approx(1.0).margin(1e-12));
  CHECK(rotation_distance(fused.ranked[0].cMo, a.cMo) < 1e-9);
  CHECK(translation_distance(fused.ranked[0].cMo, a.cMo) < 1e-9);

  // Close together (half a bandwidth): the density's mode, next to the
  // confidence-weighted mean.
  const auto b = at(25, 30, 5, 161, 120, 0.40, 0.75);
  const auto c = at(25, 30, 5, 165, 120, 0.40, 0.25);
  fused = integrate_cues({cue({b}), cue({c})}, kCamera);
  REQUIRE(fused.ranked.size() == 1);
  CHECK(fused.ranked[0].u == Approx(0.75 * 161 + 0.25 * 165).margin(0.1));
  CHECK(fused.ranked[0].u < 162.0);  // pulled towards the heavier cue
  CHECK(fused.ranked[0].confidence <= 0.5);
}

TEST_CASE("the order of the cues does not change the result") {
  const std::vector<Cue> cues{cue({at(20, 40, 0, 100, 80, 0.40, 0.9), at(30, 120, 10, 200, 150, 0.35, 0.6)}),
                              cue({at(10, -60, 40, 60, 200, 0.5, 0.8), at(31, 119, 9, 199, 151, 0.351, 0.5)}),
                              cue({at(30, 120.5, 10.2, 200.2, 150.1, 0.349, 0.7)})};
  const ObjectHypotheses forward = integrate_cues(cues, kCamera);
  const ObjectHypotheses backward = integrate_cues({cues[2], cues[0], cues[1]}, kCamera);
  REQUIRE(forward.ranked.size() == backward.ranked.size());
  for (std::size_t i = 0; i < forward.ranked.size(); ++i) {
    CHECK(forward.ranked[i].confidence == Approx(backward.ranked[i].confidence).margin(1e-9));
    CHECK(rotation_distance(forward.ranked[i].cMo, backward.ranked[i].cMo) < 1e-6);
  }
}

TEST_CASE("one pose seen at the pole clusters once, however phi and alpha share its in-plane rotation") {
  // theta 1 deg: phi 0 / alpha 30 and phi 180 / alpha -150 are two rotations
  // 2 deg apart, far apart in (phi, alpha).
  const auto a = at(1, 0, 30, 160, 120, 0.4, 0.8);
  const auto b = at(1, 180, -150, 160, 120, 0.4, 0.8, "log_polar");
  REQUIRE(pose::angular_error(a.cMo, b.cMo) == Approx(2 * kDegree).margin(1e-6));
  const ObjectHypotheses fused = integrate_cues({cue({a}), cue({b})}, kCamera);
  REQUIRE(fused.ranked.size() == 1);
  CHECK(fused.ranked[0].confidence > 0.75);
  CHECK(pose::angular_error(fused.ranked[0].cMo, a.cMo) == Approx(1 * kDegree).margin(0.05 * kDegree));
}

TEST_CASE("objects are clustered apart, confidences stay in [0, 1], cue weights scale them") {
  const auto socket = at(20, 20, 0, 150, 120, 0.4, 0.9);
  const auto carton = at(20, 20, 0, 150, 120, 0.4, 0.9, "tensor", "milk_carton");
  ObjectHypotheses fused = integrate_cues({cue({socket, carton})}, kCamera);
  REQUIRE(fused.ranked.size() == 2);
  CHECK(fused.ranked[0].object != fused.ranked[1].object);
  for (const auto& h : fused.ranked) CHECK((h.confidence >= 0.0 && h.confidence <= 1.0));

  // A cue weighted 0.5 beside a current one: its share is a third.
  fused = integrate_cues({cue({socket}), cue({at(35, 100, 0, 60, 60, 0.3, 1.0)}, 0.5)}, kCamera);
  REQUIRE(fused.ranked.size() == 2);
  CHECK(fused.ranked[0].confidence == Approx(0.9 / 1.5));
  CHECK(fused.ranked[1].confidence == Approx(0.5 / 1.5));
  CHECK(integrate_cues({}, kCamera).empty());
  CHECK_THROWS_WITH(integrate_cues({cue({socket}, -1)}, kCamera), Catch::Contains("negative or non-finite weight"));
  MultiCueOptions bad;
  bad.rotation_bandwidth = 2.0;
  CHECK_THROWS_WITH(integrate_cues({cue({socket})}, kCamera, bad), Catch::Contains("rotation_bandwidth"));
}

TEST_CASE("minimum_confidence leaves weak hypotheses out, hypotheses caps the list") {
  MultiCueOptions options;
  options.minimum_confidence = 0.5;
  options.hypotheses = 1;
  const ObjectHypotheses fused =
      integrate_cues({cue({at(20, 40, 0, 100, 80, 0.4, 0.45), at(30, 120, 10, 200, 150, 0.35, 0.6),
                           at(10, -60, 40, 60, 200, 0.5, 0.55)})},
                     kCamera, options);
  REQUIRE(fused.ranked.size() == 1);
  CHECK(fused.ranked[0].confidence == Approx(0.6));
}

TEST_CASE("state 4: the 2D algorithm's roll and position extended with the best 3D estimate") {
  const auto truth = at(30, 60, 20, 170, 110, 0.38, 1.0);
  // The 3D estimate: right view angles and depth, roll 6 deg off, 4 px off.
  const auto estimate_3d = at(30, 60, 26, 174, 107, 0.38, 0.7);
  // The 2D algorithm trained on another view (theta 20): its roll about the
  // optical axis and its position are the truth's, its view angles are not.
  ObjectHypothesis in_plane = truth;
  in_plane.algorithm = "two_d";
  in_plane.confidence = 0.9;

  const ObjectHypothesis extended = extend_in_plane(in_plane, estimate_3d, kCamera);
  CHECK(extended.algorithm == "two_d");
  CHECK(extended.confidence == 0.9);
  CHECK(extended.u == Approx(170).margin(1e-9));
  CHECK(extended.v == Approx(110).margin(1e-9));
  CHECK(extended.cMo.translation.z() == Approx(0.38));
  CHECK(pose::roll_error(extended.cMo, truth.cMo) < 1e-9);
  CHECK(pose::angular_error(extended.cMo, truth.cMo) < 1e-9);

  // With the 2D hypothesis from a view 10 deg off in theta, its twist still
  // fixes the roll, and the 3D view angles are kept.
  const auto tilted = at(20, 60, 20, 170, 110, 0.5, 0.9, "two_d");
  const ObjectHypothesis kept = extend_in_plane(tilted, estimate_3d, kCamera);
  CHECK(kept.theta == Approx(30 * kDegree).margin(1e-9));
  CHECK(kept.cMo.translation.z() == Approx(0.38));
  // Rz(20) Rx(10) Rz(-26) twists by exactly -6 deg: the truth again.
  CHECK(pose::roll_error(kept.cMo, truth.cMo) < 1e-9);
  CHECK(pose::angular_error(kept.cMo, truth.cMo) < 1e-9);
}

TEST_CASE("a cue that saw nothing lowers the confidence; over views the current view's cues are the reference") {
  const auto seen = at(20, 40, 0, 100, 80, 0.40, 0.8);
  ObjectHypotheses fused = integrate_cues({cue({seen}), cue({})}, kCamera);
  REQUIRE(fused.ranked.size() == 1);
  CHECK(fused.ranked[0].confidence == Approx(0.4));
  // Two current cues and two past views that saw nothing: 0.8 of 2.
  fused = integrate_cues({cue({seen}), cue({}), cue({}, 0.7), cue({}, 0.49)}, kCamera, {}, 2.0);
  CHECK(fused.ranked[0].confidence == Approx(0.4));
  // A past view that agrees raises it.
  fused = integrate_cues({cue({seen}), cue({}), cue({seen}, 0.7)}, kCamera, {}, 2.0);
  CHECK(fused.ranked[0].confidence == Approx((0.8 + 0.7 * 0.8) / 2));
  CHECK_THROWS_WITH(integrate_cues({cue({seen})}, kCamera, {}, -1.0), Catch::Contains("reference weight"));
}
