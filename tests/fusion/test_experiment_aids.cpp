#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "visatec/fusion/corrupt_hypotheses.hpp"
#include "visatec/fusion/cue_names.hpp"
#include "visatec/knowledge/view_coordinates.hpp"
#include "visatec/pose/pose_errors.hpp"

using namespace visatec;
using namespace visatec::fusion;

namespace {
constexpr double kDegree = M_PI / 180.0;
const std::vector<std::string> kInputs = {"estimates_1", "estimates_2", "in_plane"};
}  // namespace

TEST_CASE("cue names: a comma-separated list of known inputs, spaces dropped, each once") {
  CHECK(parse_cue_names("", kInputs).empty());
  CHECK(parse_cue_names("  ", kInputs).empty());
  CHECK(parse_cue_names("estimates_2, in_plane", kInputs) == std::vector<std::string>{"estimates_2", "in_plane"});
  CHECK(parse_cue_names("in_plane,in_plane", kInputs) == std::vector<std::string>{"in_plane"});
  CHECK_THROWS_WITH(parse_cue_names("estimates_1, estimates_9", kInputs),
                    Catch::Contains("'estimates_9' is not an input") && Catch::Contains("estimates_1, estimates_2, in_plane"));
  CHECK_THROWS_AS(parse_cue_names("estimates_1,,in_plane", kInputs), std::invalid_argument);
  CHECK_THROWS_AS(parse_cue_names("estimates_1,", kInputs), std::invalid_argument);
}

TEST_CASE("a corrupt estimator: the rotation turned by the given angle, position and confidence kept") {
  const CameraModel camera = CameraModel::from_fov(320, 240, 40 * kDegree);
  knowledge::ViewCoordinates view;
  view.theta = 20 * kDegree;
  view.phi = 60 * kDegree;
  view.alpha = 10 * kDegree;
  view.u = 180;
  view.v = 100;
  view.depth = 0.4;
  ObjectHypotheses given;
  ObjectHypothesis h;
  h.cMo = knowledge::cMo_from_view(view, camera);
  h.confidence = 0.8;
  h.object = "power_socket";
  given.ranked = {h, h};
  for (double angle_deg : {0.0, 20.0, 45.0}) {
    const ObjectHypotheses wrong = corrupt_hypotheses(given, angle_deg * kDegree, camera);
    REQUIRE(wrong.ranked.size() == 2);
    for (const auto& w : wrong.ranked) {
      CHECK(pose::angular_error(w.cMo, h.cMo) == Approx(angle_deg * kDegree).margin(1e-9));
      CHECK(pose::position_error(w.cMo, h.cMo) == Approx(0).margin(1e-12));
      CHECK(w.confidence == 0.8);
      CHECK(w.object == "power_socket");
      CHECK(w.u == Approx(180).margin(1e-6));
      CHECK(w.v == Approx(100).margin(1e-6));
      // the labels describe the turned pose
      knowledge::ViewCoordinates labels{w.theta, w.phi, w.alpha, w.u, w.v, 0.4};
      CHECK(pose::angular_error(knowledge::cMo_from_view(labels, camera), w.cMo) < 1e-6);
    }
  }
  CHECK(corrupt_hypotheses(ObjectHypotheses{}, 0.3, camera).empty());
}
