// Node adapters of the tensor features, run with NodeHarness.
#include <catch2/catch.hpp>

#include <cmath>

#include "feature_option_checks.hpp"
#include "test_tensor_scenes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/features/features_nodes.hpp"
#include "visatec/features/scene_tensor.hpp"
#include "visatec/features/tensor_doublets.hpp"

using namespace visatec;
using namespace visatec::features;
namespace scenes = visatec::features::test_scenes;

TEST_CASE("features.OrientationTensor outputs the (a, b, c) field of the plain function") {
  Registry registry;
  register_features_nodes(registry);
  testing::NodeHarness node(registry, "features.OrientationTensor", {{"integration_sigma", 1.5}});
  const cv::Mat image = scenes::render({32, 32}, 0.1, {scenes::wedge({15.5, 16.2}, 0.3, 1.4, 0.9)}, 4);
  node.set_input("image", image);
  node.process();
  const cv::Mat& tensor = node.output<cv::Mat>("tensor");
  REQUIRE(tensor.type() == CV_32FC3);
  CHECK(cv::norm(tensor, orientation_tensor(image, {1.0, 1.5}), cv::NORM_INF) == 0.0);
  CHECK_THROWS_AS(testing::NodeHarness(registry, "features.OrientationTensor", {{"derivative_sigma", 0.0}}),
                  ParamError);
}

TEST_CASE("features.SceneTensor2D and features.TensorDoublets find a square's corners and pair them") {
  Registry registry;
  register_features_nodes(registry);
  REQUIRE(registry.find_type("scene_tensor_features"));
  REQUIRE(registry.find_type("tensor_doublets"));
  const std::vector<cv::Point2d> square = {{14.3, 12.6}, {45.3, 14.1}, {43.8, 45.1}, {12.8, 43.6}};
  cv::Mat image = scenes::render({60, 58}, 0.15, {{square, 0.85}}, 6);
  cv::Mat eight;
  image.convertTo(eight, CV_8U, 255.0);

  testing::NodeHarness detector(registry, "features.SceneTensor2D");
  detector.set_input("image", eight);
  detector.process();
  const auto& features = detector.output<SceneTensorFeatures>("features");
  const auto& keypoints = detector.output<Keypoints>("keypoints");
  REQUIRE(features.size() == 4);
  REQUIRE(keypoints.size() == 4);
  for (const auto& corner : square) {
    bool found = false;
    for (const auto& k : keypoints)
      if (std::hypot(k.position.x - corner.x, k.position.y - corner.y) < 0.3) {
        found = true;
        CHECK(k.attribute("opening_angle") == Approx(std::acos(-1.0) / 2).margin(0.02));
        CHECK(k.attribute("c1", -1) + k.attribute("c2", -1) + k.attribute("c3", -1) == Approx(1.0));
        CHECK(k.response > 0.0);
        for (const char* name : {"peak_x", "tensor_norm", "line0_normal_x", "line0_distance", "line1_direction",
                                 "line1_centre_y", "line1_covariance_xy", "line0_weight"})
          CHECK(std::isfinite(k.attribute(name, std::nan(""))));
      }
    CHECK(found);
  }
  CHECK(detector.output<cv::Mat>("response").type() == CV_32F);
  CHECK(detector.output<cv::Mat>("rank").type() == CV_32FC3);
  CHECK(detector.output<cv::Mat>("response").size() == eight.size());

  // grid_step 1 (every pixel analysed) finds the same corners; a second frame through
  // the same node (its detector's buffers reused) gives the same result.
  testing::NodeHarness every_pixel(registry, "features.SceneTensor2D", {{"grid_step", std::int64_t(1)}});
  for (int frame = 0; frame < 2; ++frame) {
    every_pixel.set_input("image", eight);
    every_pixel.process();
    const auto& full = every_pixel.output<SceneTensorFeatures>("features");
    REQUIRE(full.size() == features.size());
    for (std::size_t n = 0; n < full.size(); ++n) CHECK(full[n].position == features[n].position);
  }
  testing::NodeHarness strongest(registry, "features.SceneTensor2D", {{"max_keypoints", std::int64_t(2)}});
  strongest.set_input("image", eight);
  strongest.process();
  CHECK(strongest.output<SceneTensorFeatures>("features").size() == 2);
  CHECK(strongest.output<Keypoints>("keypoints").size() == 2);
  CHECK_THROWS_AS(testing::NodeHarness(registry, "features.SceneTensor2D", {{"grid_step", std::int64_t(5)}}),
                  ParamError);

  testing::NodeHarness grouping(registry, "features.TensorDoublets", {{"neighbours", std::int64_t(2)}});
  grouping.set_input("features", features);
  grouping.process();
  const auto& doublets = grouping.output<TensorDoublets>("doublets");
  CHECK(doublets.size() == 4);  // each corner with its two neighbours along the sides
  for (const auto& d : doublets) {
    CHECK(d.gamma == Approx(31.0).margin(0.5));
    CHECK(std::abs(d.beta1) == Approx(std::acos(-1.0) / 4).margin(0.02));
  }

  const auto problems =
      test_checks::parameter_problems("features.TensorDoublets", {"min_distance: 60.0", "max_distance: 50.0"});
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].where.line == test_checks::kFirstParamLine + 1);
  CHECK_THAT(problems[0].message, Catch::Contains("'max_distance': must exceed min_distance"));
  CHECK_THROWS_AS(testing::NodeHarness(registry, "features.SceneTensor2D", {{"threshold", 2.0}}), ParamError);
  testing::NodeHarness bad(registry, "features.SceneTensor2D");
  bad.set_input("image", cv::Mat(5, 5, CV_8UC2, cv::Scalar::all(0)));
  CHECK_THROWS_WITH(bad.process(), Catch::Contains("2-channel"));
}
