// silhouette.Pose as a node: from initial_pose in the world or from incoming
// hypotheses, out come ranked hypotheses with the silhouette overlap.
#include <algorithm>

#include <catch2/catch.hpp>

#include "silhouette_test_views.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/nodes/builtin_nodes.hpp"
#include "visatec/silhouette/model_silhouette.hpp"
#include "visatec/silhouette/silhouette_pose.hpp"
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

// With history_views the hypotheses out are the fits over views (this view
// alone would rank a single-view fit first, free in its weak direction): of the
// best single-view fit and of those fitting this view well, one for fits that
// landed on the same pose; a start that found nothing is dropped. A kept view
// from nearly this direction is replaced by this one and leaves the fit with it.
TEST_CASE("silhouette.Pose with history_views sends the fits over views, the nearly repeated view replaced") {
  Registry registry;
  register_builtin_nodes(registry);
  const auto model = silhouette::SurfaceModel::of_object("power_socket", {144});
  const auto view_at = [](int theta, int phi) { return test::silhouette_view(160, 120, theta, phi, 0.4); };
  const auto mask = [&](const test::SilhouetteView& v) {
    return silhouette::extract_silhouette(model.samples(), v.camera, v.cMo).mask;
  };
  // Two starts a degree and two off the truth, whose single-view fits land
  // together, and one 30 cm away that finds nothing.
  const auto starts = [](const test::SilhouetteView& v) {
    ObjectHypotheses h;
    h.ranked.push_back({"power_socket", "start", test::perturbed(v.cMo, 1.0 * test::kDegree, {1, 0, 0}, {0, 0, 0.02}),
                        0, 0, 0, 1, 0, 0, 0.9});
    h.ranked.push_back({"power_socket", "start", test::perturbed(v.cMo, 2.0 * test::kDegree, {0, 1, 1}, {0, 0, 0.02}),
                        0, 0, 0, 1, 0, 0, 0.8});
    h.ranked.push_back({"power_socket", "start", Pose::from_array({0.3, 0.3, 0.4, 0, 0, 0}), 0, 0, 0, 1, 0, 0, 0.7});
    return h;
  };
  const test::SilhouetteView a = view_at(25, 10), b = view_at(25, 60);
  // The third view 2 deg from the newest kept view, then 2 deg from the
  // oldest: either way it replaces that one, which leaves its fit.
  struct Case {
    test::SilhouetteView again, other;
  };
  for (const Case& c : {Case{view_at(27, 60), a}, Case{view_at(27, 10), b}}) {
    testing::NodeHarness node(registry, "silhouette.Pose",
                              {{"levels", std::vector<double>{144}}, {"hypotheses", 3}, {"history_views", 3},
                               {"history_spacing_deg", 5.0}});
    for (const test::SilhouetteView* v : {&a, &b, &c.again}) {
      node.set_input("image", mask(*v));
      node.set_input("camera", v->camera);
      node.set_input("initial", starts(*v));
      node.process();
    }
    const auto& out = node.output<ObjectHypotheses>("hypotheses");
    REQUIRE(out.ranked.size() == 1);

    // The same by hand: the starts fitted on the third view (the first two
    // land within 2 deg and 5 mm, the third fits nothing), then the best of
    // them over the other view and the third.
    silhouette::SilhouettePoseOptions options;
    options.levels = {144};
    const silhouette::ImageOutline outline = silhouette::image_outline(mask(c.again), c.again.camera);
    std::vector<Pose> single_starts;
    for (const auto& h : starts(c.again).ranked) single_starts.push_back(h.cMo);
    const auto single = silhouette::estimate_poses(outline, c.again.camera, model, single_starts, options);
    REQUIRE(single.size() == 3);
    CHECK(rotation_distance(single[0].cMo, single[1].cMo) < 2.0 * test::kDegree);
    CHECK(translation_distance(single[0].cMo, single[1].cMo) < 0.005);
    CHECK(single[2].fit < 0.9);
    const std::size_t best = single[0].fit >= single[1].fit ? 0 : 1;
    const std::vector<silhouette::OutlineView> views{
        {silhouette::image_outline(mask(c.other), c.other.camera), c.other.camera}, {outline, c.again.camera}};
    const auto joint = silhouette::estimate_pose(views, model, c.again.wMc * single[best].cMo, options);
    CHECK(out.ranked[0].confidence == joint.fit);
    CHECK(rotation_distance(out.ranked[0].cMo, c.again.wMc.inverse() * joint.wMo) < 1e-12);
    CHECK(translation_distance(out.ranked[0].cMo, c.again.wMc.inverse() * joint.wMo) < 1e-12);
    CHECK(rotation_distance(out.ranked[0].cMo, c.again.cMo) < 3.0 * test::kDegree);

    // The replaced view is gone and the third kept: a fourth view is fitted
    // with the other view and the third.
    const test::SilhouetteView d = view_at(35, 120);
    node.set_input("image", mask(d));
    node.set_input("camera", d.camera);
    node.set_input("initial", starts(d));
    node.process();
    const auto& next = node.output<ObjectHypotheses>("hypotheses");
    REQUIRE(next.ranked.size() == 1);
    const silhouette::ImageOutline outline_d = silhouette::image_outline(mask(d), d.camera);
    std::vector<Pose> starts_d;
    for (const auto& h : starts(d).ranked) starts_d.push_back(h.cMo);
    const auto single_d = silhouette::estimate_poses(outline_d, d.camera, model, starts_d, options);
    const std::size_t best_d = single_d[0].fit >= single_d[1].fit ? 0 : 1;
    const std::vector<silhouette::OutlineView> three{views[0], views[1], {outline_d, d.camera}};
    const auto joint_d = silhouette::estimate_pose(three, model, d.wMc * single_d[best_d].cMo, options);
    CHECK(next.ranked[0].confidence == joint_d.fit);
    CHECK(rotation_distance(next.ranked[0].cMo, d.wMc.inverse() * joint_d.wMo) < 1e-12);
  }
}

TEST_CASE("several starts fitted over the same views give what one call each gives") {
  const auto model = silhouette::SurfaceModel::of_object("power_socket", {144});
  std::vector<silhouette::OutlineView> views;
  for (const auto& [theta, phi] : std::vector<std::pair<int, int>>{{20, 40}, {30, 100}}) {
    const test::SilhouetteView v = test::silhouette_view(160, 120, theta, phi, 0.4);
    views.push_back({silhouette::image_outline(silhouette::extract_silhouette(model.samples(), v.camera, v.cMo).mask,
                                               v.camera),
                     v.camera});
  }
  silhouette::SilhouettePoseOptions options;
  options.levels = {144};
  const std::vector<Pose> starts{test::perturbed(Pose{}, 2.0 * test::kDegree, {1, 0, 0}, {0, 0, 0.02}),
                                 test::perturbed(Pose{}, 3.0 * test::kDegree, {0, 1, 0}, {0, 0, 0.02}),
                                 test::perturbed(Pose{}, 1.0 * test::kDegree, {1, 1, 1}, {0, 0, 0.02})};
  const auto together = silhouette::estimate_poses(views, model, starts, options);
  REQUIRE(together.size() == starts.size());
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const auto alone = silhouette::estimate_pose(views, model, starts[k], options);
    CHECK(rotation_distance(together[k].wMo, alone.wMo) == 0.0);
    CHECK(translation_distance(together[k].wMo, alone.wMo) == 0.0);
    CHECK(together[k].fit == alone.fit);
    CHECK(rotation_distance(alone.wMo, Pose{}) < 2.0 * test::kDegree);  // the object at the world origin
  }
}

TEST_CASE("distinct_poses keeps a pose unless it lies within both tolerances of an earlier kept one") {
  const Pose origin;
  const auto turned = [](double deg) { return test::perturbed(Pose{}, deg * test::kDegree, {0, 0, 1}, {0, 0, 0}); };
  const auto moved = [](double metres) { return Pose::from_array({metres, 0, 0, 0, 0, 0}); };
  using silhouette::distinct_poses;
  const double two_deg = 2.0 * test::kDegree;
  CHECK(distinct_poses({}, two_deg, 0.005).empty());
  CHECK(distinct_poses({origin, turned(1.0), moved(0.004)}, two_deg, 0.005) == std::vector<std::size_t>{0});
  CHECK(distinct_poses({origin, turned(3.0), moved(0.006)}, two_deg, 0.005) == std::vector<std::size_t>{0, 1, 2});
  // Compared with the kept ones only: 1.5 deg from the second, 3 from the first.
  CHECK(distinct_poses({origin, turned(3.0), turned(4.5)}, two_deg, 0.005) == std::vector<std::size_t>{0, 1});
  // Within one tolerance but not the other: distinct.
  CHECK(distinct_poses({origin, test::perturbed(moved(0.01), 0.5 * test::kDegree, {1, 0, 0}, {0, 0, 0})}, two_deg,
                       0.005) == std::vector<std::size_t>{0, 1});
}
