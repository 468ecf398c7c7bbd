#include <catch2/catch.hpp>

#include <cmath>

#include "test_tensor_scenes.hpp"
#include "visatec/features/scene_tensor.hpp"

using namespace visatec::features;
namespace scenes = visatec::features::test_scenes;

namespace {
const double kPi = std::acos(-1.0);
double radians(double degrees) { return degrees * kPi / 180.0; }

// The detected feature closest to `truth`, or nullptr.
const SceneTensorFeature* closest(const SceneTensorFeatures& features, cv::Point2d truth) {
  const SceneTensorFeature* best = nullptr;
  double best_distance = 1e9;
  for (const auto& f : features) {
    const double d = std::hypot(f.position.x - truth.x, f.position.y - truth.y);
    if (d < best_distance) best_distance = d, best = &f;
  }
  return best;
}
}  // namespace

TEST_CASE("scene tensor corners lie within 0.3 px of the true vertex for openings of 30 to 150 degrees") {
  const cv::Point2d vertex(24.37, 23.71);
  for (double opening : {30.0, 45.0, 60.0, 90.0, 120.0, 150.0}) {
    for (double first_arm : {10.0, 75.0, 200.0}) {
      const cv::Mat image = scenes::render({48, 48}, 0.2, {scenes::wedge(vertex, radians(first_arm), radians(opening), 0.8)});
      const SceneTensorFeatures features = detect_scene_tensor_features(image);
      const SceneTensorFeature* f = closest(features, vertex);
      INFO("opening " << opening << " first arm " << first_arm << " features " << features.size());
      REQUIRE(f != nullptr);
      const double error = std::hypot(f->position.x - vertex.x, f->position.y - vertex.y);
      INFO("position " << f->position << " peak " << f->peak << " error " << error << " opening angle "
                       << f->opening_angle() * 180 / kPi);
      CHECK(error < 0.3);
      CHECK(std::abs(f->opening_angle() - radians(opening)) < radians(1.0));
    }
  }
}
