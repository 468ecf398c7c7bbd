// The renderer's contract besides geometry: clear errors for a missing or
// failing povray, deterministic output, batch equals single views, lights.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "sim_test_support.hpp"
#include "visatec/sim/render.hpp"
#include "visatec/sim/sim_error.hpp"
#include "visatec/sim/temporary_directory.hpp"

using namespace visatec;
using visatec::sim::testing::look_at;
using visatec::sim::testing::scene_path;

namespace {

const CameraModel kSmall = CameraModel::from_fov(96, 72, 60.0 * M_PI / 180.0);

Pose overview() { return look_at({0.0, -0.3, 0.35}, {0, 0, 0.02}); }

sim::RenderOptions fast_options() {
  sim::RenderOptions options;
  options.antialias_depth = 2;
  options.declarations = {{"Background", 4}, {"Object", 2}, {"Clutter", 1}};
  return options;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

}  // namespace

TEST_CASE("a missing povray binary is one clear error", "[sim][errors]") {
  auto options = fast_options();
  options.povray = "/nonexistent/bin/povray";
  CHECK_THROWS_WITH(sim::render(scene_path("workplace.pov"), kSmall, overview(), options),
                    Catch::Contains("cannot start '/nonexistent/bin/povray'") &&
                        Catch::Contains("No such file or directory"));
  options.povray = "no-such-povray-program-in-path";
  CHECK_THROWS_AS(sim::render(scene_path("workplace.pov"), kSmall, overview(), options), sim::SimError);
}

TEST_CASE("a failing povray is one clear error with its exit status", "[sim][errors]") {
  auto options = fast_options();
  options.povray = "false";
  CHECK_THROWS_WITH(sim::render(scene_path("workplace.pov"), kSmall, overview(), options),
                    Catch::Contains("povray (false) failed") && Catch::Contains("exit status 1"));
  // `true` succeeds but renders nothing.
  options.povray = "true";
  CHECK_THROWS_WITH(sim::render(scene_path("workplace.pov"), kSmall, overview(), options),
                    Catch::Contains("wrote 0 images for 1 views"));
}

TEST_CASE("a scene error reports povray's own message", "[sim][errors]") {
  sim::TemporaryDirectory folder;
  const auto scene = folder.path() / "broken.pov";
  std::ofstream(scene) << "sphere { <0, 0, 0>, 1 pigment { colour rgb 1 }\n";  // unclosed brace
  CHECK_THROWS_WITH(sim::render(scene, kSmall, overview(), fast_options()),
                    Catch::Contains("failed on") && Catch::Contains("Parse Error"));
  CHECK_THROWS_WITH(sim::render(folder.path() / "absent.pov", kSmall, overview()), Catch::Contains("does not exist"));
  auto options = fast_options();
  options.declarations = {{"bad name", 1}};
  CHECK_THROWS_WITH(sim::render(scene_path("workplace.pov"), kSmall, overview(), options),
                    Catch::Contains("not an SDL identifier"));
  options = fast_options();
  options.declarations["Background"] = 7;  // the scene's own #error
  CHECK_THROWS_WITH(sim::render(scene_path("workplace.pov"), kSmall, overview(), options),
                    Catch::Contains("Background must be 1, 2, 3 or 4"));
}

TEST_CASE("an unresponsive povray is killed after the timeout", "[sim][errors]") {
  sim::TemporaryDirectory folder;
  // A shell that waits for a child of its own: the kill must reach both.
  const auto hang = folder.path() / "hanging-povray";
  std::ofstream(hang) << "#!/bin/sh\nsleep 30\necho never\n";
  std::filesystem::permissions(hang, std::filesystem::perms::owner_all);
  auto options = fast_options();
  options.povray = hang;
  options.timeout = std::chrono::seconds(1);
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(sim::render(scene_path("workplace.pov"), kSmall, overview(), options),
                    Catch::Contains("did not finish within 1 s") && Catch::Contains("killed"));
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(3));
}

TEST_CASE("renders are deterministic and a batch renders the same views as single runs", "[sim]") {
  const auto options = fast_options();
  const std::vector<Pose> poses = {overview(), look_at({0.2, 0.15, 0.3}, {0, 0, 0}, 0.4)};
  const auto batch = sim::render_batch(scene_path("workplace.pov"), kSmall, poses, options);
  REQUIRE(batch.size() == 2);
  const cv::Mat first = sim::render(scene_path("workplace.pov"), kSmall, poses[0], options);
  const cv::Mat second = sim::render(scene_path("workplace.pov"), kSmall, poses[1], options);
  CHECK(identical(first, batch[0]));
  CHECK(identical(second, batch[1]));
  CHECK_FALSE(identical(batch[0], batch[1]));
  CHECK(first.cols == 96);
  CHECK(first.rows == 72);
  CHECK(first.type() == CV_8UC3);
  CHECK(cv::mean(first)[0] > 5);  // not black: the scene and lights are there
}

TEST_CASE("switching light B off darkens the scene, both off leaves only ambient", "[sim]") {
  auto options = fast_options();
  options.antialias_depth = 0;
  const auto both = sim::render(scene_path("workplace.pov"), kSmall, overview(), options);
  options.light_b.on = false;
  const auto a_only = sim::render(scene_path("workplace.pov"), kSmall, overview(), options);
  options.light_a.on = false;
  const auto none = sim::render(scene_path("workplace.pov"), kSmall, overview(), options);
  const double mean_both = cv::mean(both)[1], mean_a = cv::mean(a_only)[1], mean_none = cv::mean(none)[1];
  CHECK(mean_both > mean_a + 2);
  CHECK(mean_a > mean_none + 2);
}

TEST_CASE("the generated include holds one camera per view and the world transform", "[sim]") {
  const std::vector<Pose> poses(3, overview());
  const auto text = sim::view_include(kSmall, poses, {});
  CHECK_THAT(text, Catch::Contains("#declare VisatecViewCount = 3;"));
  CHECK_THAT(text, Catch::Contains("matrix <1, 0, 0,  0, 0, 1,  0, 1, 0,  0, 0, 0>"));
  CHECK_THAT(text, Catch::Contains("VisatecLightA = 1"));
  CHECK_THROWS_AS(sim::view_include(kSmall, {}, {}), sim::SimError);
}

TEST_CASE("apply_distortion moves an ideal point to its distorted projection", "[sim]") {
  CameraModel camera = CameraModel::from_fov(200, 150, 70.0 * M_PI / 180.0);
  camera.distortion = {-0.25, 0.08, 0.001, -0.002, 0.0};
  // A bright 3x3 dot at an ideal (undistorted) pixel.
  const cv::Point ideal_pixel(40, 30);
  cv::Mat ideal(150, 200, CV_8UC1, cv::Scalar(0));
  cv::rectangle(ideal, ideal_pixel - cv::Point(1, 1), ideal_pixel + cv::Point(1, 1), cv::Scalar(255), cv::FILLED);
  const cv::Mat distorted = sim::apply_distortion(ideal, camera);
  // Where OpenCV's model sends that ray.
  const cv::Point3d ray((ideal_pixel.x - camera.cx()) / camera.fx(), (ideal_pixel.y - camera.cy()) / camera.fy(), 1);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(std::vector<cv::Point3d>{ray}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(camera.camera_matrix),
                    camera.distortion, expected);
  const cv::Moments m = cv::moments(distorted, false);
  REQUIRE(m.m00 > 0);
  CHECK(std::abs(m.m10 / m.m00 - expected[0].x) < 0.3);
  CHECK(std::abs(m.m01 / m.m00 - expected[0].y) < 0.3);
  CHECK(cv::norm(expected[0] - cv::Point2d(ideal_pixel)) > 2);  // the distortion did move it
  camera.distortion.clear();
  CHECK(identical(sim::apply_distortion(ideal, camera), ideal));
}
