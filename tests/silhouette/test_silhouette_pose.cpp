// Pose from the silhouette: the model's own silhouette image, then a POV-Ray
// view, recovered from a start 10 deg away.
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "silhouette_test_views.hpp"
#include "visatec/silhouette/model_silhouette.hpp"
#include "visatec/silhouette/silhouette_pose.hpp"

using namespace visatec;
using namespace visatec::silhouette;

namespace {

const SurfaceModel& socket_model() {
  static const SurfaceModel model = SurfaceModel::of_object("power_socket", {5, 10, 20, 144});
  return model;
}

Eigen::Vector3d socket_centre() {
  const ObjectGeometry& g = object_geometry("power_socket");
  return 0.5 * (g.lower() + g.upper());
}

}  // namespace

TEST_CASE("the 3D silhouette lies on the outline of the model's virtual image") {
  const test::SilhouetteView view = test::silhouette_view(160, 120, 30, 20, 0.4);
  const ModelSilhouette s = extract_silhouette(socket_model().samples(), view.camera, view.cMo);
  REQUIRE(s.points.size() > 50);
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const cv::Point2d p = view.camera.project(view.cMo.transform(s.points[k]));
    CHECK(cv::norm(p - s.image_points[k]) < 1e-9);
  }
  CHECK(cv::countNonZero(s.mask) > 500);
}

TEST_CASE("the model's own silhouette image gives its pose back from 10 deg away") {
  const test::SilhouetteView view = test::silhouette_view(320, 240, 30, 50, 0.4);
  cv::Mat image = extract_silhouette(socket_model().samples(), view.camera, view.cMo).mask;
  for (const Eigen::Vector3d axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.2, 0.6, -0.8)}) {
    const Pose start = test::perturbed(view.cMo, 10 * test::kDegree, axis, socket_centre());
    const SilhouettePoseResult r = estimate_pose(image, view.camera, socket_model(), start);
    INFO("rotation error " << rotation_distance(r.cMo, view.cMo) / test::kDegree << " deg, translation "
                           << translation_distance(r.cMo, view.cMo) * 1000 << " mm");
    // Measured 0.85 deg and 2.7 mm: the rasterised mask's outline is not the
    // mesh's exact projection.
    CHECK(rotation_distance(r.cMo, view.cMo) < 1.0 * test::kDegree);
    CHECK(translation_distance(r.cMo, view.cMo) < 0.004);
    CHECK(r.fit > 0.95);
  }
}

// The goal; measured 0.27 deg and 0.39 mm.
TEST_CASE("a rendered view of the power socket gives its pose within 0.5 deg and 2 mm from 10 deg away") {
  const test::SilhouetteView view = test::silhouette_view(320, 240, 30, 50, 0.4);
  const cv::Mat image = test::render_silhouette_view("power_socket", view, 1);
  const Pose start = test::perturbed(view.cMo, 10 * test::kDegree, Eigen::Vector3d(0.6, -0.3, 0.7), socket_centre());
  const SilhouettePoseResult r = estimate_pose(image, view.camera, socket_model(), start);
  INFO("rotation error " << rotation_distance(r.cMo, view.cMo) / test::kDegree << " deg, translation "
                         << translation_distance(r.cMo, view.cMo) * 1000 << " mm, fit " << r.fit);
  CHECK(rotation_distance(r.cMo, view.cMo) < 0.5 * test::kDegree);
  CHECK(translation_distance(r.cMo, view.cMo) < 0.002);
  CHECK(r.fit > 0.95);
}

TEST_CASE("the chroma outline keeps a dark red face on grey and leaves out a grey shadow; brightness does not") {
  const CameraModel camera = CameraModel::from_fov(80, 60, 40 * test::kDegree);
  cv::Mat image(60, 80, CV_8UC3, cv::Scalar(90, 90, 90));                               // grey belt
  cv::rectangle(image, {10, 30}, {60, 50}, cv::Scalar(20, 20, 20), cv::FILLED);         // its shadow
  cv::rectangle(image, {20, 10}, {49, 29}, cv::Scalar(20, 20, 200), cv::FILLED);        // lit red top
  cv::rectangle(image, {20, 30}, {49, 39}, cv::Scalar(5, 5, 45), cv::FILLED);           // dark red side
  const ImageOutline chroma = image_outline(image, camera, 0.0, OutlineChannel::chroma);
  cv::Mat object = cv::Mat::zeros(60, 80, CV_8U);
  cv::rectangle(object, {20, 10}, {49, 39}, cv::Scalar(255), cv::FILLED);
  CHECK(cv::countNonZero(chroma.mask != object) == 0);
  const ImageOutline brightness = image_outline(image, camera, 0.0, OutlineChannel::brightness);
  CHECK(cv::countNonZero(brightness.mask != object) > 100);
}

TEST_CASE("the fit over views with one view is the single view's fit, in the world") {
  const test::SilhouetteView view = test::silhouette_view(320, 240, 30, 50, 0.4);
  const cv::Mat image = extract_silhouette(socket_model().samples(), view.camera, view.cMo).mask;
  const Pose start = test::perturbed(view.cMo, 10 * test::kDegree, Eigen::Vector3d(1, 0, 0), socket_centre());
  const SilhouettePoseResult single = estimate_pose(image, view.camera, socket_model(), start);
  const MultiViewPoseResult over_views =
      estimate_pose({OutlineView{image_outline(image, view.camera), view.camera}}, socket_model(), view.wMc * start);
  const Pose single_in_world = view.wMc * single.cMo;
  CHECK(rotation_distance(over_views.wMo, single_in_world) < 1e-9);
  CHECK(translation_distance(over_views.wMo, single_in_world) < 1e-9);
  CHECK(over_views.fit == single.fit);
  CHECK(over_views.iterations == single.iterations);
  CHECK(over_views.rays == single.rays);
  // A view without its place in the world cannot join.
  CameraModel unplaced = view.camera;
  unplaced.wMc.reset();
  CHECK_THROWS(estimate_pose({OutlineView{image_outline(image, view.camera), unplaced}}, socket_model(), start));
  CHECK_THROWS(estimate_pose(std::vector<OutlineView>{}, socket_model(), start));
}

// Each view's fit has its own error of about a degree (the sampled model's
// outline against the render's, in a direction the view constrains weakly);
// five views 10 deg apart constrain each other's weak directions.
TEST_CASE("five rendered views 10 deg apart, fitted together, beat the centre view alone") {
  struct Direction {
    int theta, phi;
  };
  const Direction sets[][5] = {{{20, 160}, {10, 160}, {30, 160}, {20, 130}, {20, 190}},
                               {{30, 0}, {20, 0}, {40, 0}, {30, 330}, {30, 30}}};
  for (const auto& set : sets) {
    std::vector<OutlineView> views;
    Pose centre_alone;
    for (int k = 4; k >= 0; --k) {  // the centre view last: the newest
      const test::SilhouetteView v = test::silhouette_view(320, 240, set[k].theta, set[k].phi, 0.4);
      const cv::Mat image = test::render_silhouette_view("power_socket", v, 0);
      if (k == 0) centre_alone = v.wMc * estimate_pose(image, v.camera, socket_model(), v.cMo).cMo;
      views.push_back({image_outline(image, v.camera), v.camera});
    }
    SilhouettePoseOptions finest;
    finest.levels = {kAllPhaseVectors};
    const MultiViewPoseResult joint = estimate_pose(views, socket_model(), centre_alone, finest);
    const Pose wMo;  // the object at the world origin
    INFO("centre view theta " << set[0].theta << " phi " << set[0].phi << ": alone "
                              << rotation_distance(centre_alone, wMo) / test::kDegree << " deg, five views "
                              << rotation_distance(joint.wMo, wMo) / test::kDegree << " deg, "
                              << translation_distance(joint.wMo, wMo) * 1000 << " mm");
    // Measured: alone 1.10 and 1.18 deg, together 0.45 and 0.30 deg.
    CHECK(rotation_distance(joint.wMo, wMo) < 0.6 * test::kDegree);
    CHECK(rotation_distance(joint.wMo, wMo) < 0.6 * rotation_distance(centre_alone, wMo));
    CHECK(translation_distance(joint.wMo, wMo) < 0.0015);
    CHECK(joint.fit > 0.95);
  }
}

TEST_CASE("starts fitted together in parallel give each start's own fit, bit for bit, in the starts' order") {
  const test::SilhouetteView view = test::silhouette_view(320, 240, 30, 50, 0.4);
  const cv::Mat image = extract_silhouette(socket_model().samples(), view.camera, view.cMo).mask;
  const ImageOutline outline = image_outline(image, view.camera);
  std::vector<Pose> starts;
  for (const Eigen::Vector3d axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.2, 0.6, -0.8), Eigen::Vector3d(0, 1, 0)})
    starts.push_back(test::perturbed(view.cMo, 8 * test::kDegree, axis, socket_centre()));
  const std::vector<SilhouettePoseResult> together = estimate_poses(outline, view.camera, socket_model(), starts);
  REQUIRE(together.size() == starts.size());
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const SilhouettePoseResult alone = estimate_pose(outline, view.camera, socket_model(), starts[k]);
    CHECK(together[k].cMo.to_array() == alone.cMo.to_array());
    CHECK(together[k].fit == alone.fit);
    CHECK(together[k].iterations == alone.iterations);
    CHECK(together[k].rays == alone.rays);
  }
  CHECK(estimate_poses(outline, view.camera, socket_model(), {}).empty());
}
