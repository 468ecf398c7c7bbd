// silhouette.Pose as a node: from initial_pose in the world or from incoming
// hypotheses, out come ranked hypotheses with the silhouette overlap.
#include <catch2/catch.hpp>

#include "silhouette_test_views.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/nodes/builtin_nodes.hpp"
#include "visatec/silhouette/model_silhouette.hpp"
#include "visatec/silhouette/surface_model.hpp"

using namespace visatec;

TEST_CASE("silhouette.Pose refines initial_pose and incoming hypotheses into ranked hypotheses") {
  Registry registry;
  register_builtin_nodes(registry);
  const test::SilhouetteView view = test::silhouette_view(160, 120, 25, 10, 0.4);
  const auto model = silhouette::SurfaceModel::of_object("power_socket", {144});
  const cv::Mat image = silhouette::extract_silhouette(model.samples(), view.camera, view.cMo).mask;

  testing::NodeHarness node(registry, "silhouette.Pose",
                            {{"initial_pose", std::vector<double>{0.005, -0.004, 0, 0, 0, 0.08}}});
  node.set_input("image", image);
  node.set_input("camera", view.camera);
  node.process();
  const auto& from_world = node.output<ObjectHypotheses>("hypotheses");
  REQUIRE(from_world.ranked.size() == 1);
  CHECK(from_world.ranked[0].object == "power_socket");
  CHECK(from_world.ranked[0].algorithm == "silhouette_pose");
  CHECK(rotation_distance(from_world.ranked[0].cMo, view.cMo) < 2.0 * test::kDegree);  // measured 1.1 deg on this 160x120 mask
  CHECK(from_world.ranked[0].theta == Approx(25 * test::kDegree).margin(0.035));
  CHECK(from_world.ranked[0].confidence > 0.9);

  ObjectHypotheses initial;
  initial.ranked.push_back({"power_socket", "elsewhere", Pose::from_array({0.3, 0.3, 0.1, 0, 0, 0}), 0, 0, 0, 1, 0, 0, 0.9});
  initial.ranked.push_back({"power_socket", "elsewhere", from_world.ranked[0].cMo, 0, 0, 0, 1, 0, 0, 0.5});
  testing::NodeHarness refine(registry, "silhouette.Pose", {});
  refine.set_input("image", image);
  refine.set_input("camera", view.camera);
  refine.set_input("initial", initial);
  refine.process();
  const auto& refined = refine.output<ObjectHypotheses>("hypotheses");
  REQUIRE(refined.ranked.size() == 2);
  CHECK(refined.ranked[0].confidence > 0.9);  // the good start ranks first
  CHECK(refined.ranked[1].confidence < 0.5);
}

TEST_CASE("silhouette.Pose with history_views fits the kept views with the current one and keeps distinct views") {
  Registry registry;
  register_builtin_nodes(registry);
  const auto model = silhouette::SurfaceModel::of_object("power_socket", {144});
  testing::NodeHarness node(registry, "silhouette.Pose",
                            {{"levels", std::vector<double>{144}},
                             {"initial_pose", std::vector<double>{0.002, -0.002, 0, 0, 0, 0.03}},
                             {"history_views", 3},
                             {"history_spacing_deg", 5.0}});
  // The model's own silhouette images from three directions, the second
  // repeated: it replaces itself instead of taking a second place.
  std::vector<double> fits;
  for (const auto& [theta, phi] : std::vector<std::pair<int, int>>{{25, 10}, {25, 60}, {25, 60}, {35, 120}}) {
    const test::SilhouetteView view = test::silhouette_view(160, 120, theta, phi, 0.4);
    node.set_input("image", silhouette::extract_silhouette(model.samples(), view.camera, view.cMo).mask);
    node.set_input("camera", view.camera);
    node.process();
    const auto& out = node.output<ObjectHypotheses>("hypotheses");
    REQUIRE(out.ranked.size() == 1);
    // Masks of 160x120 pixels: measured up to 2.1 deg (the single-view test above: 1.1 deg).
    CHECK(rotation_distance(out.ranked[0].cMo, view.cMo) < 3.0 * test::kDegree);
    fits.push_back(out.ranked[0].confidence);
  }
  for (double fit : fits) CHECK(fit > 0.9);

  // Views are placed in the world by their camera's wMc: without it, a clear error.
  testing::NodeHarness unplaced(registry, "silhouette.Pose", {{"history_views", 2}});
  const test::SilhouetteView view = test::silhouette_view(160, 120, 25, 10, 0.4);
  ObjectHypotheses initial;
  initial.ranked.push_back({"power_socket", "elsewhere", view.cMo, 0, 0, 0, 1, 0, 0, 0.9});
  CameraModel no_place = view.camera;
  no_place.wMc.reset();
  unplaced.set_input("image", silhouette::extract_silhouette(model.samples(), view.camera, view.cMo).mask);
  unplaced.set_input("camera", no_place);
  unplaced.set_input("initial", initial);
  CHECK_THROWS_WITH(unplaced.process(), Catch::Contains("history_views > 1") && Catch::Contains("wMc"));
}
