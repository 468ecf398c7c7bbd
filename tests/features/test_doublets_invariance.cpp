// Tensor doublets: alpha and beta invariant to rotation and scale (seed 2.1.6).
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "test_tensor_scenes.hpp"
#include "visatec/features/scene_tensor.hpp"
#include "visatec/features/tensor_doublets.hpp"

using namespace visatec::features;
namespace scenes = visatec::features::test_scenes;

namespace {
const double kPi = std::acos(-1.0);
double degrees(double radians) { return radians * 180.0 / kPi; }

// An irregular pentagon (interior angles between about 80 and 135 degrees).
std::vector<scenes::Polygon> scene(cv::Point2d centre, double angle, double scale) {
  const std::vector<std::vector<cv::Point2d>> shapes = {
      {{22, 30}, {58, 20}, {76, 44}, {60, 74}, {26, 66}},
  };
  std::vector<scenes::Polygon> polygons;
  for (const auto& shape : shapes) {
    scenes::Polygon p;
    p.intensity = 0.8;
    for (const auto& v : shape)
      p.vertices.push_back(scenes::transform(v, {48, 48}, angle, scale, centre - cv::Point2d(48, 48)));
    polygons.push_back(p);
  }
  return polygons;
}

int index_near(const SceneTensorFeatures& features, cv::Point2d p) {
  for (std::size_t n = 0; n < features.size(); ++n)
    if (std::hypot(features[n].position.x - p.x, features[n].position.y - p.y) < 1.0) return int(n);
  return -1;
}
}  // namespace

TEST_CASE("tensor doublet invariants change by at most 0.5 degrees under rotation and 2x scale") {
  const std::vector<cv::Point2d> pentagon = {{22, 30}, {58, 20}, {76, 44}, {60, 74}, {26, 66}};
  TensorDoubletOptions params;
  params.max_distance = 200.0;  // the 2x copy doubles the distances
  params.neighbours = 4;

  const cv::Mat reference_image = scenes::render({96, 96}, 0.2, scene({48, 48}, 0.0, 1.0), 6);
  const SceneTensorFeatures reference = detect_scene_tensor_features(reference_image);
  const TensorDoublets reference_doublets = tensor_doublets(reference, params);

  struct Case {
    double angle, scale;
    cv::Size size;
  };
  for (const Case c : {Case{0.61, 1.0, {96, 96}}, Case{0.0, 2.0, {192, 192}}, Case{-1.9, 2.0, {192, 192}}}) {
    const cv::Point2d centre(c.size.width / 2.0, c.size.height / 2.0);
    const cv::Mat image = scenes::render(c.size, 0.2, scene(centre, c.angle, c.scale), 6);
    const SceneTensorFeatures moved = detect_scene_tensor_features(image);
    INFO("angle " << c.angle << " scale " << c.scale);
    int compared = 0;
    for (const TensorDoublet& d : reference_doublets) {
      // Only doublets between two pentagon vertices: those are the known geometry.
      bool first_is_vertex = false, second_is_vertex = false;
      for (const auto& v : pentagon) {
        first_is_vertex |= std::hypot(d.first_position.x - v.x, d.first_position.y - v.y) < 0.3;
        second_is_vertex |= std::hypot(d.second_position.x - v.x, d.second_position.y - v.y) < 0.3;
      }
      if (!first_is_vertex || !second_is_vertex) continue;
      const auto to_moved = [&](cv::Point2d p) {
        return scenes::transform(p, {48, 48}, c.angle, c.scale, centre - cv::Point2d(48, 48));
      };
      const int first = index_near(moved, to_moved(d.first_position));
      const int second = index_near(moved, to_moved(d.second_position));
      REQUIRE(first >= 0);
      REQUIRE(second >= 0);
      const TensorDoublet m = make_doublet(moved, first, second);
      CHECK(std::abs(degrees(m.alpha1 - d.alpha1)) <= 0.5);
      CHECK(std::abs(degrees(m.alpha2 - d.alpha2)) <= 0.5);
      CHECK(std::abs(degrees(std::remainder(m.beta1 - d.beta1, 2 * kPi))) <= 0.5);
      CHECK(std::abs(degrees(std::remainder(m.beta2 - d.beta2, 2 * kPi))) <= 0.5);
      CHECK(m.gamma == Approx(c.scale * d.gamma).epsilon(0.01));
      CHECK(std::abs(degrees(std::remainder(m.phi - d.phi - c.angle, 2 * kPi))) <= 0.5);
      ++compared;
    }
    CHECK(compared >= 5);
  }
}

TEST_CASE("tensor doublets join each feature with its nearest within the distance limits") {
  // Features on a line at x = 0, 2, 10, 20, 30, 100 (only positions matter here).
  SceneTensorFeatures features;
  for (double x : {0.0, 2.0, 10.0, 20.0, 30.0, 100.0}) {
    SceneTensorFeature f;
    f.position = {x, 5.0};
    f.lines[0].direction = {1, 0};
    f.lines[1].direction = {0, 1};
    features.push_back(f);
  }
  TensorDoubletOptions params;  // 3 neighbours within [3, 50]
  const TensorDoublets doublets = tensor_doublets(features, params);
  auto has = [&](int a, int b) {
    for (const auto& d : doublets)
      if (d.first == a && d.second == b) return true;
    return false;
  };
  CHECK_FALSE(has(0, 1));  // 2 px: too close
  CHECK(has(0, 2));
  CHECK(has(0, 3));
  CHECK(has(0, 4));
  CHECK_FALSE(has(4, 5));  // 70 px: too far
  for (const auto& d : doublets) {
    CHECK(d.first < d.second);
    CHECK(d.alpha1 == Approx(kPi / 2));
    CHECK(d.gamma == Approx(features[std::size_t(d.second)].position.x - features[std::size_t(d.first)].position.x));
    CHECK(d.phi == Approx(0.0).margin(1e-12));
    // Bisector at 45 degrees (down-right), the other feature to the right: beta1 = +45 deg.
    CHECK(degrees(d.beta1) == Approx(45.0));
    CHECK(degrees(d.beta2) == Approx(-135.0));  // from the direction (-1, 0) toward the first
  }
  std::set<std::pair<int, int>> unique;
  for (const auto& d : doublets) unique.insert({d.first, d.second});
  CHECK(unique.size() == doublets.size());
  CHECK_THROWS_WITH(tensor_doublets(features, {0, 3, 50}), Catch::Contains("neighbours"));
  CHECK_THROWS_WITH(tensor_doublets(features, {3, 60, 50}), Catch::Contains("max_distance"));
}
