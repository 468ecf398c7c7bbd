#include <catch2/catch.hpp>

#include <cmath>

#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/fusion/fusion_nodes.hpp"
#include "visatec/knowledge/view_coordinates.hpp"
#include "visatec/pose/pose_errors.hpp"

using namespace visatec;

namespace {

constexpr double kDegree = M_PI / 180.0;
const CameraModel kCamera = CameraModel::from_fov(320, 240, 40 * kDegree);

ObjectHypotheses one(double theta_deg, double phi_deg, double confidence) {
  knowledge::ViewCoordinates view;
  view.theta = theta_deg * kDegree;
  view.phi = phi_deg * kDegree;
  view.u = 160;
  view.v = 120;
  view.depth = 0.4;
  ObjectHypothesis h;
  h.object = "power_socket";
  h.algorithm = "tensor";
  h.cMo = knowledge::cMo_from_view(view, kCamera);
  h.theta = view.theta;
  h.phi = view.phi;
  h.u = view.u;
  h.v = view.v;
  h.confidence = confidence;
  ObjectHypotheses out;
  out.ranked = {h};
  return out;
}

}  // namespace

TEST_CASE("fusion.MultiCue: ignore leaves an input out, corrupt turns one from a tick on") {
  Registry registry;
  register_fusion_nodes(registry);
  const ObjectHypotheses weak = one(20, 40, 0.5), strong = one(35, 120, 0.9);

  testing::NodeHarness all(registry, "fusion.MultiCue", {{"history_views", std::int64_t(1)}});
  all.set_input("camera", kCamera);
  all.set_input("estimates_1", weak);
  all.set_input("estimates_2", strong);
  all.process();
  CHECK(pose::angular_error(all.output<ObjectHypotheses>("hypotheses").ranked.front().cMo, strong.ranked[0].cMo) < 1e-6);

  testing::NodeHarness ignoring(registry, "fusion.MultiCue",
                                {{"history_views", std::int64_t(1)}, {"ignore", std::string("estimates_2, in_plane")}});
  ignoring.set_input("camera", kCamera);
  ignoring.set_input("estimates_1", weak);
  ignoring.set_input("estimates_2", strong);
  ignoring.process();
  const auto& left = ignoring.output<ObjectHypotheses>("hypotheses");
  REQUIRE(left.ranked.size() == 1);
  CHECK(pose::angular_error(left.ranked.front().cMo, weak.ranked[0].cMo) < 1e-6);

  testing::NodeHarness corrupt(registry, "fusion.MultiCue",
                               {{"history_views", std::int64_t(1)},
                                {"corrupt", std::string("estimates_1")},
                                {"corrupt_from", std::int64_t(1)},
                                {"corrupt_rotation_deg", 30.0}});
  for (int tick = 0; tick < 3; ++tick) {
    corrupt.set_input("camera", kCamera);
    corrupt.set_input("estimates_1", weak);
    corrupt.process();
    const double error = pose::angular_error(corrupt.output<ObjectHypotheses>("hypotheses").ranked.front().cMo,
                                             weak.ranked[0].cMo);
    CHECK(error == Approx(tick < 1 ? 0.0 : 30 * kDegree).margin(1e-6));
  }
}
