// Probe (not for commit): joint fit error over a survey ring vs the model's grid size.
#include <catch2/catch.hpp>
#include <cstdio>
#include <chrono>
#include "silhouette_test_views.hpp"
#include "visatec/silhouette/silhouette_pose.hpp"

using namespace visatec;
using namespace visatec::silhouette;

TEST_CASE("probe grid", "[.probe]") {
  const char* obj = std::getenv("PROBE_OBJECT") ? std::getenv("PROBE_OBJECT") : "power_socket";
  const double theta = std::getenv("PROBE_THETA") ? atof(std::getenv("PROBE_THETA")) : 15;
  const double phi = std::getenv("PROBE_PHI") ? atof(std::getenv("PROBE_PHI")) : 25;
  const double dist = std::getenv("PROBE_DIST") ? atof(std::getenv("PROBE_DIST")) : 0.4;
  const int w = std::getenv("PROBE_W") ? atoi(std::getenv("PROBE_W")) : 320;
  const double ring = 25 * test::kDegree;
  test::SilhouetteView centre = test::silhouette_view(w, w * 3 / 4, theta, phi, dist);
  const bool placed = std::getenv("PROBE_PLACED") != nullptr;
  const double roll = std::getenv("PROBE_ROLL") ? atof(std::getenv("PROBE_ROLL")) : 0;
  const Pose wMo = placed ? Pose::from_array({0.08, -0.05, 0, 0, 0, 0.4}) : Pose();
  centre.wMc = wMo * knowledge::half_sphere_view({theta * test::kDegree, phi * test::kDegree, roll * test::kDegree, dist});
  centre.camera.wMc = centre.wMc;
  centre.cMo = centre.wMc.inverse() * wMo;
  auto render = [&](const test::SilhouetteView& v) {
    sim::RenderOptions options;
    options.antialias_depth = 0;
    options.threads = 1;
    options.declarations = {{"Object", double(knowledge::find_sim_object(obj)->id)}, {"Background", 1},
                            {"ObjectX", placed ? 0.08 : 0.0}, {"ObjectY", placed ? -0.05 : 0.0}, {"ObjectYaw", placed ? 0.4 : 0.0}};
    return sim::render(std::filesystem::path(VISATEC_SOURCE_DIR) / "sim/scenes/workplace.pov", v.camera, v.wMc, options);
  };
  std::vector<OutlineView> views;
  const Eigen::Matrix3d r = centre.wMc.rotation_matrix();
  for (int k = 0; k < 6; ++k) {
    const double around = 2 * M_PI * k / 6;
    const Eigen::Vector3d axis = std::cos(around) * r.col(0) + std::sin(around) * r.col(1);
    Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
    turn.linear() = Eigen::AngleAxisd(ring, axis).toRotationMatrix();
    turn.translation() = wMo.translation - turn.linear() * wMo.translation;
    test::SilhouetteView v = centre;
    v.wMc = Pose::from_isometry(turn * centre.wMc.to_isometry());
    v.camera.wMc = v.wMc;
    v.cMo = v.wMc.inverse() * wMo;
    views.push_back({image_outline(render(v), v.camera, std::getenv("PROBE_THRESHOLD") ? atof(std::getenv("PROBE_THRESHOLD")) : 0.0), v.camera});
  }
  views.push_back({image_outline(render(centre), centre.camera, std::getenv("PROBE_THRESHOLD") ? atof(std::getenv("PROBE_THRESHOLD")) : 0.0), centre.camera});
  std::vector<std::pair<int, int>> grids = {{288, 73}, {576, 145}};
  for (auto [az, pol] : grids) {
    const SurfaceModel model = SurfaceModel::of_object(obj, {kAllPhaseVectors}, az, pol);
    SilhouettePoseOptions o;
    o.levels = {kAllPhaseVectors};
    
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d axis = s == 0 ? Eigen::Vector3d(1, 0, 0) : s == 1 ? Eigen::Vector3d(0, 1, 0) : s == 2 ? Eigen::Vector3d(1, 1, 0) : Eigen::Vector3d(-1, 1, 0.3);
      const double start_deg = std::getenv("PROBE_START") ? atof(std::getenv("PROBE_START")) : 1.0;
      const Eigen::Vector3d axis2 = s < 4 ? axis : Eigen::Vector3d(std::cos(s * 0.7), std::sin(s * 0.7), 0.2 * (s % 3 - 1));
      const Pose start = wMo * test::perturbed(Pose(), start_deg * (s < 4 ? 1.0 : 0.5 + 0.15 * s) * test::kDegree, axis2, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.001, -0.001, 0.0));
      const auto t0 = std::chrono::steady_clock::now();
      const MultiViewPoseResult j = estimate_pose(views, model, start, o);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      // error split: tilt of the centre camera's axis
      const Pose cMo_est = centre.wMc.inverse() * j.wMo;
      const Eigen::Matrix3d E = centre.cMo.rotation_matrix().transpose() * cMo_est.rotation_matrix();
      const Eigen::AngleAxisd aa(E);
      std::printf("%s %dx%d start %d: rot %.3f deg trans %.2f mm fit %.4f rms %.3f it %d %.0f ms axis %.2f %.2f %.2f\n", obj, az, pol, s,
                  rotation_distance(j.wMo, wMo) / test::kDegree, translation_distance(j.wMo, wMo) * 1000, j.fit,
                  j.rms_pixels, j.iterations, ms, aa.axis().x(), aa.axis().y(), aa.axis().z());
    }
  }
}
#include <opencv2/imgcodecs.hpp>
#include "visatec/silhouette/model_silhouette.hpp"
TEST_CASE("probe masks", "[.probe]") {
  const char* obj = std::getenv("PROBE_OBJECT") ? std::getenv("PROBE_OBJECT") : "power_socket";
  const double theta = atof(std::getenv("PROBE_THETA")), phi = atof(std::getenv("PROBE_PHI")), dist = atof(std::getenv("PROBE_DIST")), roll = atof(std::getenv("PROBE_ROLL"));
  const int w = std::getenv("PROBE_W") ? atoi(std::getenv("PROBE_W")) : 320;
  test::SilhouetteView v = test::silhouette_view(w, w * 3 / 4, theta, phi, dist);
  const Pose wMo = Pose::from_array({0.08, -0.05, 0, 0, 0, 0.4});
  v.wMc = wMo * knowledge::half_sphere_view({theta * test::kDegree, phi * test::kDegree, roll * test::kDegree, dist});
  v.camera.wMc = v.wMc;
  v.cMo = v.wMc.inverse() * wMo;
  sim::RenderOptions options;
  options.threads = 1;
  options.declarations = {{"Object", double(knowledge::find_sim_object(obj)->id)}, {"Background", 1}, {"ObjectX", 0.08}, {"ObjectY", -0.05}, {"ObjectYaw", 0.4}};
  const cv::Mat image = sim::render(std::filesystem::path(VISATEC_SOURCE_DIR) / "sim/scenes/workplace.pov", v.camera, v.wMc, options);
  const ImageOutline outline = image_outline(image, v.camera);
  const SurfaceModel model = SurfaceModel::of_object(obj, {kAllPhaseVectors});
  const ModelSilhouette s = extract_silhouette(model.level(0), v.camera, v.cMo);
  cv::Mat vis(image.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x)
      vis.at<cv::Vec3b>(y, x) = cv::Vec3b(0, outline.mask.at<uchar>(y, x), s.mask.at<uchar>(y, x));
  cv::imwrite("/tmp/probe_image.png", image);
  cv::imwrite("/tmp/probe_masks.png", vis);
  std::printf("threshold %.1f image px %d model px %d\n", outline.threshold, cv::countNonZero(outline.mask), cv::countNonZero(s.mask));
}
