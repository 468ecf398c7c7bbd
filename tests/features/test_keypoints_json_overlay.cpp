// features.KeypointsWriteJson and features.KeypointsOverlay: the plain functions and the nodes.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "feature_option_checks.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/features/features_nodes.hpp"
#include "visatec/features/keypoint_json.hpp"
#include "visatec/features/keypoint_overlay.hpp"

using namespace visatec;
using namespace visatec::features;

namespace {
std::filesystem::path fresh_folder(const std::string& name) {
  const auto folder = std::filesystem::path(VISATEC_BINARY_DIR) / "test_output" / name;
  std::filesystem::remove_all(folder);
  return folder;
}
Keypoints sample_keypoints() {
  Keypoint a;
  a.position = {12.25, 7.5};
  a.response = 3.5;
  a.attributes = {{"c2", 0.75}, {"line0_direction", -1.25}, {"undefined", std::nan("")}};
  Keypoint b;
  b.position = {1, 2};
  b.response = 0.5;
  return {a, b};
}
}  // namespace

TEST_CASE("features.KeypointsWriteJson writes one parsable file per tick with every attribute") {
  Registry registry;
  register_features_nodes(registry);
  const auto folder = fresh_folder("write_json");
  testing::NodeHarness writer(registry, "features.KeypointsWriteJson", {{"path", std::string("nested/{tick:02}/keypoints.json")}},
                              folder);
  writer.set_input("keypoints", sample_keypoints());
  writer.process();
  writer.set_input("keypoints", Keypoints{});
  writer.process();
  writer.close();

  std::ifstream in(folder / "nested/00/keypoints.json");
  REQUIRE(in);
  const nlohmann::json document = nlohmann::json::parse(in);
  CHECK(document["tick"] == 0);
  REQUIRE(document["keypoints"].size() == 2);
  const auto& first = document["keypoints"][0];
  CHECK(first["x"].get<double>() == 12.25);
  CHECK(first["y"].get<double>() == 7.5);
  CHECK(first["response"].get<double>() == 3.5);
  CHECK(first["c2"].get<double>() == 0.75);
  CHECK(first["line0_direction"].get<double>() == -1.25);
  CHECK(first["undefined"].is_null());
  CHECK(document["keypoints"][1].size() == 3);

  std::int64_t tick = -1;
  const Keypoints back = read_keypoints_json(folder / "nested/01/keypoints.json", &tick);
  CHECK(tick == 1);
  CHECK(back.empty());
  const Keypoints round = read_keypoints_json(folder / "nested/00/keypoints.json");
  REQUIRE(round.size() == 2);
  CHECK(round[0].attribute("c2") == 0.75);
  CHECK(std::isnan(round[0].attribute("undefined")));
  CHECK(round[0].attributes.front().first == "c2");  // order kept
}

TEST_CASE("keypoints JSON errors name the file and the cause") {
  Registry registry;
  register_features_nodes(registry);
  const auto problems = test_checks::parameter_problems("features.KeypointsWriteJson", {"path: fixed.json"});
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].where.line == test_checks::kFirstParamLine);
  CHECK_THAT(problems[0].message, Catch::Contains("'path': ") && Catch::Contains("has no {tick}"));
  CHECK_THROWS_AS(testing::NodeHarness(registry, "features.KeypointsWriteJson"), ParamError);

  const auto folder = fresh_folder("json_errors");
  std::filesystem::create_directories(folder);
  { std::ofstream(folder / "blocker") << "a file, not a folder"; }
  CHECK_THROWS_WITH(write_keypoints_json(folder / "blocker" / "k.json", 0, {}), Catch::Contains("blocker"));
  CHECK_THROWS_WITH(read_keypoints_json(folder / "missing.json"),
                    Catch::Contains("missing.json") && Catch::Contains("cannot open"));
  { std::ofstream(folder / "garbled.json") << "{\"tick\": 1, \"keypoints\": ["; }
  CHECK_THROWS_WITH(read_keypoints_json(folder / "garbled.json"), Catch::Contains("malformed"));
  {
    std::ofstream(folder / "wrong.json")
        << "{\"tick\": 1, \"keypoints\": [{\"x\": \"left\", \"y\": 1, \"response\": 0}]}";
  }
  CHECK_THROWS_WITH(read_keypoints_json(folder / "wrong.json"), Catch::Contains("not a number"));
}

TEST_CASE("features.KeypointsOverlay draws keypoints, segment rays and doublets in colour") {
  Registry registry;
  register_features_nodes(registry);
  testing::NodeHarness overlay(registry, "features.KeypointsOverlay", {{"radius", 4.0}, {"line_length", 12.0}});
  const cv::Mat grey(40, 60, CV_8U, cv::Scalar(0));
  Keypoint k;
  k.position = {20, 20};
  k.attributes = {{"line0_direction", 0.0}, {"line1_direction", std::acos(-1.0) / 2}};
  Keypoint other;
  other.position = {50, 10};
  TensorDoublets doublets(1);
  doublets[0].first_position = k.position;
  doublets[0].second_position = other.position;
  overlay.set_input("image", grey);
  overlay.set_input("keypoints", Keypoints{k, other});
  overlay.set_input("doublets", doublets);
  overlay.process();
  const cv::Mat& out = overlay.output<cv::Mat>("image");
  REQUIRE(out.type() == CV_8UC3);
  REQUIRE(out.size() == grey.size());
  // Line 0 (red) to the right, line 1 (blue) down, the circle green, the doublet yellow.
  CHECK(out.at<cv::Vec3b>(20, 30)[2] > 150);
  CHECK(out.at<cv::Vec3b>(30, 20)[0] > 150);
  CHECK(out.at<cv::Vec3b>(16, 20)[1] > 100);
  CHECK(out.at<cv::Vec3b>(15, 35)[1] > 100);
  CHECK(out.at<cv::Vec3b>(15, 35)[2] > 100);
  CHECK(out.at<cv::Vec3b>(35, 5) == cv::Vec3b(0, 0, 0));
  CHECK(grey.at<uchar>(20, 30) == 0);  // the input is untouched

  testing::NodeHarness without(registry, "features.KeypointsOverlay");
  without.set_input("image", cv::Mat(10, 10, CV_32F, cv::Scalar(0.5)));
  without.set_input("keypoints", Keypoints{});
  without.process();
  CHECK(without.output<cv::Mat>("image").at<cv::Vec3b>(5, 5) == cv::Vec3b(128, 128, 128));
  CHECK_THROWS_WITH(draw_keypoint_overlay(cv::Mat(), {}, nullptr), Catch::Contains("empty"));

  // Covariance ellipses: centre (40, 25), 4 px along x, 1 px along y.
  Keypoint segment;
  segment.position = {30, 25};
  segment.attributes = {{"line0_direction", 0.0},      {"line0_centre_x", 40.0},     {"line0_centre_y", 25.0},
                        {"line0_covariance_xx", 16.0}, {"line0_covariance_xy", 0.0}, {"line0_covariance_yy", 1.0}};
  KeypointOverlayOptions style;
  style.line_length = 0.0;
  style.radius = 0.0;
  style.covariance = true;
  const cv::Mat ellipse = draw_keypoint_overlay(grey, {segment}, nullptr, style);
  CHECK(ellipse.at<cv::Vec3b>(25, 44)[2] > 100);  // end of the major axis
  CHECK(ellipse.at<cv::Vec3b>(24, 40)[2] > 100);  // end of the minor axis
  CHECK(ellipse.at<cv::Vec3b>(20, 40) == cv::Vec3b(0, 0, 0));
}
