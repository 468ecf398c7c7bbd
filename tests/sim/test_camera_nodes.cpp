// camera.Sim renders from the robot state through the hand-eye; `visatec
// validate` refuses what it cannot use.
#include <catch2/catch.hpp>

#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim_test_support.hpp"
#include "support/validate_graph.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/camera/camera_nodes.hpp"
#include "visatec/sim/temporary_directory.hpp"

using namespace visatec;
using visatec::sim::testing::look_at;
using visatec::sim::testing::scene_path;

namespace {

// One robot state, every tick.
class StateNode : public Node {
 public:
  static constexpr Output<RobotState> kState{"state", "a robot state"};
  static NodeSpec spec() { return NodeSpec("test.State", "a robot state, every tick").ports(kState); }
  void process(ProcessContext& context) override { kState.send(context, RobotState{}); }
};

}  // namespace

TEST_CASE("camera.Sim renders through wMc = wMt * hand_eye and reports that pose", "[sim][nodes]") {
  Registry registry;
  register_camera_nodes(registry);
  const Pose tMc = Pose::from_array({0.02, -0.01, 0.05, 0, 0, 0.2});
  const auto tMc_values = tMc.to_array();
  testing::NodeHarness camera(registry, "camera.Sim",
                              {{"scene", scene_path("marker_sphere.pov").string()},
                               {"hand_eye", std::vector<double>(tMc_values.begin(), tMc_values.end())},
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

TEST_CASE("camera.Sim renders the same views with and without its persistent povray", "[sim][nodes][persistent]") {
  Registry registry;
  register_camera_nodes(registry);
  const auto harness = [&](bool persistent) {
    return std::make_unique<testing::NodeHarness>(
        registry, "camera.Sim",
        std::map<std::string, ParamValue>{{"scene", scene_path("workplace.pov").string()},
                                     {"width", std::int64_t(80)},
                                     {"height", std::int64_t(60)},
                                     {"antialias", std::int64_t(0)},
                                     {"declarations", std::string("Object=2")},
                                     {"persistent", persistent}});
  };
  auto persistent = harness(true), per_view = harness(false);
  for (const Pose& wMc : {look_at({0.0, -0.3, 0.35}, {0, 0, 0.02}), look_at({0.2, 0.15, 0.3}, {0, 0, 0}, 0.4)}) {
    RobotState state;
    state.wMt = wMc;
    persistent->set_input("state", state);
    per_view->set_input("state", state);
    persistent->process();
    per_view->process();
    const auto& a = persistent->output<cv::Mat>("image");
    const auto& b = per_view->output<cv::Mat>("image");
    REQUIRE(a.size() == b.size());
    CHECK(cv::norm(a, b, cv::NORM_INF) == 0);
  }
}

TEST_CASE("camera.Sim: `object` shows the sim object of that name, as the scene's Object number does", "[sim][nodes]") {
  Registry registry;
  register_camera_nodes(registry);
  const auto render = [&](const std::string& object, const std::string& declarations) {
    testing::NodeHarness camera(registry, "camera.Sim",
                                {{"scene", scene_path("workplace.pov").string()},
                                 {"width", std::int64_t(80)},
                                 {"height", std::int64_t(60)},
                                 {"antialias", std::int64_t(0)},
                                 {"object", object},
                                 {"declarations", declarations},
                                 {"persistent", false}});
    RobotState state;
    state.wMt = look_at({0.05, -0.35, 0.3}, {0, 0, 0.08});
    camera.set_input("state", state);
    camera.process();
    return camera.output<cv::Mat>("image").clone();
  };
  const cv::Mat carton = render("milk_carton", "ObjectX=0.01"), numbered = render("", "Object=3, ObjectX=0.01");
  const cv::Mat socket = render("power_socket", "ObjectX=0.01");
  REQUIRE(carton.size() == numbered.size());
  CHECK(cv::norm(carton, numbered, cv::NORM_INF) == 0);
  // The carton (240 mm tall) and the socket differ in many pixels.
  cv::Mat differs;
  cv::compare(carton, socket, differs, cv::CMP_NE);
  cv::cvtColor(differs, differs, cv::COLOR_BGR2GRAY);
  CHECK(cv::countNonZero(differs) > 400);
}

TEST_CASE("camera.Sim: visatec validate refuses what it cannot render, at the parameter's line", "[sim][nodes]") {
  Registry registry;
  register_camera_nodes(registry);
  registry.add<StateNode>();
  sim::TemporaryDirectory folder;
  CameraModel written = CameraModel::from_fov(64, 48, 1.0);
  written.write(folder.path() / "camera.yaml");
  {
    std::ofstream garbage(folder.path() / "garbage.yaml");
    garbage << "%YAML:1.0\n---\nimage_width: [\n";
  }
  const std::string scene = scene_path("workplace.pov").string();
  // The parameters start on line 7, after six spaces.
  auto validate = [&](const std::string& params) {
    return visatec::test::validate_graph(registry,
                                         "nodes:\n"
                                         "  robot: {type: test.State}\n"
                                         "  camera:\n"
                                         "    type: camera.Sim\n"
                                         "    inputs: {state: robot.state}\n"
                                         "    params:\n" +
                                             params,
                                         folder.path());
  };
  const std::string node = "error: node 'camera' (camera.Sim): parameter ";
  CHECK(validate("      scene: " + scene + "\n").empty());
  CHECK(validate("      scene: " + scene + "\n      camera_file: camera.yaml\n").empty());
  CHECK_THAT(validate("      scene: /nonexistent/scene.pov\n"),
             Catch::Contains("graph.yaml:7:14: " + node + "'scene': scene file /nonexistent/scene.pov does not exist"));
  CHECK_THAT(validate("      scene: " + scene + "\n      declarations: Background\n"),
             Catch::Contains("graph.yaml:8:21: " + node + "'declarations': 'Background' is not NAME=NUMBER"));
  CHECK_THAT(validate("      scene: " + scene + "\n      declarations: \"Object=1, 2nd=3\"\n"),
             Catch::Contains("graph.yaml:8:21: ") && Catch::Contains("'2nd' is not a POV-Ray identifier"));
  CHECK(validate("      scene: " + scene + "\n      object: milk_carton\n      declarations: ObjectX=0.1\n").empty());
  CHECK_THAT(validate("      scene: " + scene + "\n      object: teapot\n"),
             Catch::Contains("graph.yaml:8:15: " + node + "'object': 'teapot' is no sim object (known: power_socket, "
                             "motor_housing, milk_carton)"));
  CHECK_THAT(validate("      scene: " + scene + "\n      object: milk_carton\n      declarations: \"Object=3\"\n"),
             Catch::Contains("graph.yaml:8:15: " + node + "'object': names the object, and declarations sets Object too"));
  CHECK_THAT(validate("      scene: " + scene + "\n      hand_eye: [1, 2, 3]\n"),
             Catch::Contains("graph.yaml:8:17: ") && Catch::Contains("needs 6 numbers, got 3"));
  CHECK_THAT(validate("      scene: " + scene + "\n      camera_file: missing.yaml\n"),
             Catch::Contains("graph.yaml:8:20: " + node + "'camera_file': ") && Catch::Contains("does not exist"));
  CHECK_THAT(validate("      scene: " + scene + "\n      camera_file: garbage.yaml\n"),
             Catch::Contains("graph.yaml:8:20: " + node + "'camera_file': "));
  CHECK_THAT(validate("      scene: " + scene + "\n      camera_file: camera.yaml\n      width: 320\n"),
             Catch::Contains("graph.yaml:9:14: " + node + "'width': is not used with camera_file"));
  CHECK_THAT(validate("      scene: " + scene + "\n      camera_file: camera.yaml\n      fov_deg: 45\n"),
             Catch::Contains("graph.yaml:9:16: " + node + "'fov_deg': is not used with camera_file"));
  CHECK_THAT(validate("      scene: " + scene + "\n      width: 0\n"), Catch::Contains("graph.yaml:8:14: "));
  CHECK_THAT(validate("      scene: " + scene + "\n      fov_deg: 180\n"), Catch::Contains("graph.yaml:8:16: "));
  CHECK_THAT(validate("      scene: " + scene + "\n      tMc: [0, 0, 0, 0, 0, 0]\n"),
             Catch::Contains("graph.yaml:8:7: ") && Catch::Contains("no parameter 'tMc'"));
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
