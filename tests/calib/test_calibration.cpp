// Camera and hand-eye calibration: on rendered boards with known intrinsics and
// hand-eye, on OpenCV's real sample boards, and on exact synthetic poses.
#include <catch2/catch.hpp>

#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "calibration_views.hpp"
#include "support/validate_graph.hpp"
#include "visatec/calib/camera_calibration.hpp"
#include "visatec/calib/hand_eye.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/calib/calib_nodes.hpp"
#include "visatec/sim/temporary_directory.hpp"

using namespace visatec;
using visatec::sim::testing::calibration_views;

namespace {

// What the calibration nodes read each tick: an image and a robot state.
class ViewNode : public Node {
 public:
  static constexpr Output<cv::Mat> kImage{"image", "a black image"};
  static constexpr Output<RobotState> kState{"state", "a robot state"};
  static NodeSpec spec() { return NodeSpec("test.View", "a black view").ports(kImage, kState); }
  void process(ProcessContext& c) override {
    kImage.send(c, cv::Mat(48, 64, CV_8UC1, cv::Scalar(0)));
    kState.send(c, RobotState{});
  }
};

constexpr double kDegree = M_PI / 180.0;

std::vector<cv::Mat> opencv_sample_boards() {
  std::vector<cv::Mat> images;
  for (int i = 1; i <= 14; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "/usr/share/doc/opencv-doc/examples/data/left%02d.jpg", i);
    if (!std::filesystem::exists(name)) continue;  // the package ships left01..left14 without left10
    images.push_back(cv::imread(name, cv::IMREAD_GRAYSCALE));
  }
  return images;
}

}  // namespace

TEST_CASE("chessboard corners in renders lie on the pin-hole projection of the board", "[calib][sim]") {
  const auto& views = calibration_views();
  for (std::size_t i = 0; i < views.images.size(); ++i) {
    const auto corners = calib::find_chessboard(views.images[i], views.board);
    REQUIRE(corners.has_value());
    // The scene centres the board on the world origin; match each true corner
    // to the nearest detection (the detector's order is its own business).
    cv::Point2d sum(0, 0);
    double squared = 0;
    for (int r = 0; r < views.board.rows; ++r)
      for (int c = 0; c < views.board.cols; ++c) {
        const Eigen::Vector3d world((c - (views.board.cols - 1) / 2.0) * views.board.square,
                                    (r - (views.board.rows - 1) / 2.0) * views.board.square, 0);
        const cv::Point2d expected = views.camera.project(views.wMc[i].inverse().transform(world));
        cv::Point2d nearest(1e9, 1e9);
        for (const auto& q : *corners)
          if (cv::norm(cv::Point2d(q) - expected) < cv::norm(nearest)) nearest = cv::Point2d(q) - expected;
        sum += nearest;
        squared += nearest.dot(nearest);
      }
    const double n = views.board.rows * views.board.cols;
    INFO("view " << i << ": mean offset " << sum / n << ", rms " << std::sqrt(squared / n));
    CHECK(cv::norm(sum / n) < 0.05);
    CHECK(std::sqrt(squared / n) < 0.2);
  }
}

TEST_CASE("calibrate_camera recovers the rendered camera's intrinsics", "[calib][sim]") {
  const auto& views = calibration_views();
  // k1, k2 only: the scene has no distortion, and tangential terms would trade off against cx, cy.
  const auto result = calib::calibrate_camera(views.images, views.board, calib::DistortionModel::Radial);
  for (std::size_t i = 0; i < result.found.size(); ++i) {
    INFO("view " << i);
    CHECK(result.found[i]);
  }
  INFO("fx " << result.camera.fx() << " fy " << result.camera.fy() << " cx " << result.camera.cx() << " cy "
             << result.camera.cy() << " rms " << result.rms);
  CHECK(std::abs(result.camera.fx() / views.camera.fx() - 1) < 0.005);
  CHECK(std::abs(result.camera.fy() / views.camera.fy() - 1) < 0.005);
  CHECK(std::abs(result.camera.cx() - views.camera.cx()) < 1.0);
  CHECK(std::abs(result.camera.cy() - views.camera.cy()) < 1.0);
  CHECK(result.rms < 0.2);
  WARN("rendered boards: fx " << result.camera.fx() << " fy " << result.camera.fy() << " cx " << result.camera.cx()
                              << " cy " << result.camera.cy() << " rms " << result.rms);
}

TEST_CASE("calib.Camera calibrates rendered boards at close and writes OpenCV YAML", "[calib][sim][nodes]") {
  const auto& views = calibration_views();
  Registry registry;
  register_calib_nodes(registry);
  sim::TemporaryDirectory folder;
  const auto file = folder.path() / "camera.yaml";
  testing::NodeHarness node(registry, "calib.Camera",
                            {{"board_cols", std::int64_t(9)}, {"board_rows", std::int64_t(6)},
                             {"square_size", 0.02}, {"path", file.string()}, {"distortion", std::string("radial")}});
  for (const auto& image : views.images) {
    node.set_input("image", image);
    node.process();
    CHECK(node.output_value("camera").empty());  // nothing before close with images = 0
  }
  node.close();
  const auto camera = CameraModel::read(file);
  CHECK(camera.width == 320);
  CHECK(camera.height == 240);
  CHECK(std::abs(camera.fx() / views.camera.fx() - 1) < 0.005);
  CHECK(std::abs(camera.fy() / views.camera.fy() - 1) < 0.005);
  CHECK(std::abs(camera.cx() - views.camera.cx()) < 1.0);
  CHECK(std::abs(camera.cy() - views.camera.cy()) < 1.0);
}

TEST_CASE("calib.Camera reaches RMS <= 0.5 px on OpenCV's real sample boards", "[calib][nodes]") {
  const auto images = opencv_sample_boards();
  REQUIRE(images.size() >= 13);  // opencv-doc is installed by tools/install-deps.sh
  Registry registry;
  register_calib_nodes(registry);
  testing::NodeHarness node(registry, "calib.Camera",
                            {{"board_cols", std::int64_t(9)}, {"board_rows", std::int64_t(6)},
                             {"square_size", 0.025}, {"images", std::int64_t(images.size())}});
  for (const auto& image : images) {
    node.set_input("image", image);
    node.process();
  }
  REQUIRE_FALSE(node.output_value("rms").empty());
  const double rms = node.output<double>("rms");
  const auto& camera = node.output<CameraModel>("camera");
  WARN("OpenCV left01..left14: rms " << rms << " px, fx " << camera.fx() << " fy " << camera.fy());
  CHECK(rms <= 0.5);
  CHECK(rms > 0.01);  // real images are never perfect: a zero would mean no work done
  CHECK(camera.width == 640);
  CHECK(camera.fx() == Approx(camera.fy()).epsilon(0.02));  // square pixels
}

TEST_CASE("calibrate_camera refuses fewer than three boards", "[calib]") {
  const cv::Mat black(240, 320, CV_8UC1, cv::Scalar(0));
  REQUIRE_FALSE(calib::find_chessboard(black, {}).has_value());
  CHECK_THROWS_WITH(calib::calibrate_camera(std::vector<cv::Mat>{black, black, black}, calib::Chessboard{}),
                    Catch::Contains("at least 3"));
  CHECK_THROWS_AS(calib::distortion_model("fisheye"), calib::CalibrationError);
}

TEST_CASE("hand_eye recovers an exact tMc from exact poses with every method", "[calib]") {
  const Pose tMc = Pose::from_array({0.04, -0.01, 0.1, 0.1, 0.2, -0.3});
  const Pose wMo = Pose::from_array({0.5, 0.1, 0.0, 0, 0, 0.4});
  std::vector<Pose> wMt, cMo;
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 8; ++i) {
    const Pose pose = Pose::from_array({0.5 + 0.1 * unit(random), 0.1 * unit(random), 0.4 + 0.05 * unit(random),
                                        M_PI + 0.4 * unit(random), 0.4 * unit(random), 0.6 * unit(random)});
    wMt.push_back(pose);
    cMo.push_back((pose * tMc).inverse() * wMo);
  }
  for (const char* name : {"tsai", "park", "horaud", "andreff", "daniilidis"}) {
    INFO(name);
    const Pose found = calib::hand_eye(wMt, cMo, calib::hand_eye_method(name));
    CHECK(rotation_distance(found, tMc) < 1e-6);
    CHECK(translation_distance(found, tMc) < 1e-6);
  }
  CHECK_THROWS_WITH(calib::hand_eye({wMt[0], wMt[1]}, {cMo[0], cMo[1]}), Catch::Contains("at least 3"));
  CHECK_THROWS_WITH(calib::hand_eye(wMt, {cMo[0]}), Catch::Contains("robot poses but"));
}

TEST_CASE("hand-eye in the sim is within 0.1 deg and 1 mm (board poses by solvePnP)", "[calib][sim]") {
  const auto& views = calibration_views();
  std::vector<Pose> cMo;
  for (const auto& image : views.images) {
    const auto pose = calib::board_pose(image, views.camera, views.board);
    REQUIRE(pose.has_value());
    cMo.push_back(*pose);
  }
  const Pose tMc = calib::hand_eye(views.wMt, cMo, calib::HandEyeMethod::Park);
  const double rotation_error = rotation_distance(tMc, views.tMc) / kDegree;
  const double translation_error = translation_distance(tMc, views.tMc);
  WARN("sim hand-eye (Park, 12 views): " << rotation_error << " deg, " << translation_error * 1000 << " mm");
  CHECK(rotation_error < 0.1);
  CHECK(translation_error < 0.001);
}

TEST_CASE("calib.HandEye solves from robot states and rendered board images and writes the hand-eye",
          "[calib][sim][nodes]") {
  const auto& views = calibration_views();
  Registry registry;
  register_calib_nodes(registry);
  sim::TemporaryDirectory folder;
  const auto file = folder.path() / "hand_eye.yaml";
  testing::NodeHarness node(registry, "calib.HandEye",
                            {{"board_cols", std::int64_t(9)}, {"board_rows", std::int64_t(6)},
                             {"square_size", 0.02}, {"poses", std::int64_t(views.images.size())},
                             {"path", file.string()}});
  CHECK(std::get<std::string>(*node.spec().find_param("method")->default_value) == "park");
  for (std::size_t i = 0; i < views.images.size(); ++i) {
    RobotState state;
    state.wMt = views.wMt[i];
    node.set_input("state", state);
    node.set_input("image", views.images[i]);
    node.set_input("camera", views.camera);
    node.process();
    CHECK(node.output_value("hand_eye").empty() == (i + 1 < views.images.size()));
  }
  const Pose tMc = node.output<Pose>("hand_eye");
  CHECK(rotation_distance(tMc, views.tMc) < 0.1 * kDegree);
  CHECK(translation_distance(tMc, views.tMc) < 0.001);
  const Pose written = calib::read_hand_eye(file);
  CHECK(translation_distance(written, tMc) < 1e-9);
}

TEST_CASE("calib.HandEye without intrinsics for an image is a clear error", "[calib][nodes]") {
  Registry registry;
  register_calib_nodes(registry);
  testing::NodeHarness node(registry, "calib.HandEye", {});
  node.set_input("state", RobotState{});
  node.set_input("image", cv::Mat(60, 80, CV_8UC3, cv::Scalar::all(0)));
  CHECK_THROWS_WITH(node.process(), Catch::Contains("needs intrinsics"));
  CHECK_THROWS_AS(testing::NodeHarness(registry, "calib.HandEye", {{"method", std::string("magic")}}), ParamError);
  CHECK_THROWS_WITH(calib::read_hand_eye("/nonexistent/hand_eye.yaml"), Catch::Contains("does not exist"));
}

TEST_CASE("calib nodes: visatec validate refuses bad parameters at their line", "[calib][nodes]") {
  Registry registry;
  register_calib_nodes(registry);
  registry.add<ViewNode>();
  sim::TemporaryDirectory folder;
  CameraModel::from_fov(64, 48, 1.0).write(folder.path() / "camera.yaml");
  // The parameters start on line 7, after six spaces.
  auto validate = [&](const std::string& type, const std::string& params) {
    return visatec::test::validate_graph(registry,
                                         "nodes:\n"
                                         "  view: {type: test.View}\n"
                                         "  calibrate:\n"
                                         "    type: " + type + "\n"
                                         "    inputs: {image: view.image" +
                                             (type == "calib.HandEye" ? ", state: view.state" : "") +
                                             "}\n"
                                             "    params:\n" +
                                             params,
                                         folder.path());
  };
  const std::string camera = "error: node 'calibrate' (calib.Camera): parameter ";
  const std::string hand_eye = "error: node 'calibrate' (calib.HandEye): parameter ";
  CHECK(validate("calib.Camera", "      path: out/camera.yaml\n").empty());
  CHECK(validate("calib.HandEye", "      camera_file: camera.yaml\n      path: hand_eye.yml\n").empty());
  CHECK_THAT(validate("calib.Camera", "      path: camera.txt\n"),
             Catch::Contains("graph.yaml:7:13: " + camera + "'path': ") && Catch::Contains("must end in .yaml"));
  CHECK_THAT(validate("calib.Camera", "      path: " + folder.path().string() + "\n"),
             Catch::Contains("graph.yaml:7:13: " + camera + "'path': ") && Catch::Contains("must end in"));
  CHECK_THAT(validate("calib.Camera", "      board_cols: 1\n"), Catch::Contains("graph.yaml:7:19: "));
  CHECK_THAT(validate("calib.Camera", "      distortion: fisheye\n"),
             Catch::Contains("graph.yaml:7:19: ") && Catch::Contains("fisheye"));
  CHECK_THAT(validate("calib.HandEye", "      camera_file: missing.yaml\n"),
             Catch::Contains("graph.yaml:7:20: " + hand_eye + "'camera_file': ") && Catch::Contains("does not exist"));
  CHECK_THAT(validate("calib.HandEye", "      path: hand_eye.csv\n"),
             Catch::Contains("graph.yaml:7:13: " + hand_eye + "'path': "));
  CHECK_THAT(validate("calib.HandEye", "      method: magic\n"), Catch::Contains("graph.yaml:7:15: "));
}
