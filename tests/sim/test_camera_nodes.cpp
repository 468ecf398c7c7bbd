// camera.Sim renders from the robot state through the hand-eye; camera.Capture
// reads frames from files and fails clearly when it cannot open its source.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim_test_support.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/nodes/camera_nodes.hpp"
#include "visatec/sim/temporary_directory.hpp"

using namespace visatec;
using visatec::sim::testing::look_at;
using visatec::sim::testing::scene_path;

TEST_CASE("camera.Sim renders through wMc = wMt * tMc and reports that pose", "[sim][nodes]") {
  Registry registry;
  register_camera_nodes(registry);
  const Pose tMc = Pose::from_array({0.02, -0.01, 0.05, 0, 0, 0.2});
  const auto tMc_values = tMc.to_array();
  testing::NodeHarness camera(registry, "camera.Sim",
                              {{"scene", scene_path("marker_sphere.pov").string()},
                               {"tMc", std::vector<double>(tMc_values.begin(), tMc_values.end())},
                               {"width", std::int64_t(160)},
                               {"height", std::int64_t(120)},
                               {"fov_deg", 50.0},
                               {"antialias", std::int64_t(4)},
                               {"declarations", std::string("MarkerX=0.01, MarkerY=0.02, MarkerZ=0, MarkerRadius=0.004")},
                               {"grayscale", true}});
  // A tool pose that puts the camera 0.3 m above, looking at a point near the marker.
  const Pose wMc = look_at({0.03, -0.05, 0.3}, {0.0, 0.0, 0.0}, 0.3);
  RobotState state;
  state.wMt = wMc * tMc.inverse();
  camera.set_input("state", state);
  camera.process();
  const auto& image = camera.output<cv::Mat>("image");
  const auto& model = camera.output<CameraModel>("camera");
  REQUIRE(model.wMc.has_value());
  CHECK(translation_distance(*model.wMc, wMc) < 1e-9);
  CHECK(rotation_distance(*model.wMc, wMc) < 1e-9);
  CHECK(image.type() == CV_8UC1);
  CHECK(image.cols == 160);
  CHECK(model.cx() == Approx(79.5));
  const cv::Moments m = cv::moments(image, false);
  REQUIRE(m.m00 > 0);
  const cv::Point2d expected = model.project(wMc.inverse().transform(Eigen::Vector3d(0.01, 0.02, 0)));
  CHECK(cv::norm(cv::Point2d(m.m10 / m.m00, m.m01 / m.m00) - expected) < 0.2);
}

TEST_CASE("camera.Sim rejects a missing scene and malformed parameters at open", "[sim][nodes]") {
  Registry registry;
  register_camera_nodes(registry);
  CHECK_THROWS_WITH(testing::NodeHarness(registry, "camera.Sim", {{"scene", std::string("/nonexistent/scene.pov")}}),
                    Catch::Contains("does not exist"));
  CHECK_THROWS_WITH(testing::NodeHarness(registry, "camera.Sim",
                                         {{"scene", scene_path("workplace.pov").string()},
                                          {"declarations", std::string("Background")}}),
                    Catch::Contains("not NAME=NUMBER"));
  CHECK_THROWS_WITH(testing::NodeHarness(registry, "camera.Sim",
                                         {{"scene", scene_path("workplace.pov").string()},
                                          {"tMc", std::vector<double>{1, 2, 3}}}),
                    Catch::Contains("6 numbers"));
  CHECK_THROWS(testing::NodeHarness(registry, "camera.Sim",
                                    {{"scene", scene_path("workplace.pov").string()},
                                     {"camera_file", std::string("/nonexistent/camera.yaml")}}));
}

TEST_CASE("camera.Sim reads its intrinsics from an OpenCV calibration file", "[sim][nodes]") {
  Registry registry;
  register_camera_nodes(registry);
  sim::TemporaryDirectory folder;
  CameraModel written;
  written.width = 64;
  written.height = 48;
  written.camera_matrix = cv::Matx33d(70, 0, 30.5, 0, 72, 25.0, 0, 0, 1);
  written.write(folder.path() / "camera.yaml");
  testing::NodeHarness camera(registry, "camera.Sim",
                              {{"scene", scene_path("workplace.pov").string()},
                               {"camera_file", "camera.yaml"},
                               {"antialias", std::int64_t(0)}},
                              folder.path());
  RobotState state;
  state.wMt = look_at({0, -0.2, 0.4}, {0, 0, 0});
  camera.set_input("state", state);
  camera.process();
  CHECK(camera.output<cv::Mat>("image").size() == cv::Size(64, 48));
  CHECK(camera.output<CameraModel>("camera").fy() == 72);
}

TEST_CASE("camera.Capture reads an image sequence and then ends the stream", "[nodes]") {
  Registry registry;
  register_camera_nodes(registry);
  sim::TemporaryDirectory folder;
  for (int i = 0; i < 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%02d.png", i);
    cv::imwrite((folder.path() / name).string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(40 * (i + 1))));
  }
  testing::NodeHarness capture(registry, "camera.Capture", {{"source", std::string("frame_%02d.png")}},
                               folder.path());
  for (int i = 0; i < 3; ++i) {
    REQUIRE_FALSE(capture.process());
    const auto& frame = capture.output<cv::Mat>("image");
    CHECK(frame.size() == cv::Size(32, 24));
    CHECK(frame.at<cv::Vec3b>(5, 5)[0] == 40 * (i + 1));
  }
  CHECK(capture.process());  // end of stream
}

TEST_CASE("camera.Capture fails clearly when it cannot open its source", "[nodes]") {
  Registry registry;
  register_camera_nodes(registry);
  CHECK_THROWS_WITH(testing::NodeHarness(registry, "camera.Capture", {{"source", std::string("/nonexistent/video.avi")}}),
                    Catch::Contains("cannot open video source '/nonexistent/video.avi'"));
  CHECK_THROWS_WITH(testing::NodeHarness(registry, "camera.Capture", {{"source", std::string("97")}}),
                    Catch::Contains("no such camera device"));
}
