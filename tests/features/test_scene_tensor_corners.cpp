// Scene-tensor features on analytic images: corners, T-junctions and crossings of
// known geometry (seed 2.1.4: the feature is the crossing of the two lines).
#include <catch2/catch.hpp>

#include <cmath>

#include "test_tensor_scenes.hpp"
#include "visatec/features/scene_tensor.hpp"

using namespace visatec::features;
namespace scenes = visatec::features::test_scenes;

namespace {
const double kPi = std::acos(-1.0);
double radians(double degrees) { return degrees * kPi / 180.0; }

const SceneTensorFeature* closest(const SceneTensorFeatures& features, cv::Point2d truth) {
  const SceneTensorFeature* best = nullptr;
  double best_distance = 1e9;
  for (const auto& f : features) {
    const double d = std::hypot(f.position.x - truth.x, f.position.y - truth.y);
    if (d < best_distance) best_distance = d, best = &f;
  }
  return best;
}
double distance(cv::Point2d a, cv::Point2d b) { return std::hypot(a.x - b.x, a.y - b.y); }
// Angle between two undirected lines given by their normals, [0, pi/2].
double line_angle(cv::Vec2d normal, double direction) {
  const cv::Vec2d along(std::cos(direction), std::sin(direction));
  return std::asin(std::min(1.0, std::abs(normal.dot(along))));
}
}  // namespace

TEST_CASE("scene tensor corners lie within 0.3 px of the true vertex for openings of 30 to 150 degrees") {
  const cv::Point2d vertex(24.37, 23.71);
  for (double opening : {30.0, 45.0, 60.0, 90.0, 120.0, 150.0}) {
    for (double first_arm : {10.0, 75.0, 200.0, 300.0}) {
      const cv::Mat image =
          scenes::render({48, 48}, 0.2, {scenes::wedge(vertex, radians(first_arm), radians(opening), 0.8)});
      const SceneTensorFeatures features = detect_scene_tensor_features(image);
      const SceneTensorFeature* f = closest(features, vertex);
      INFO("opening " << opening << " first arm " << first_arm << " features " << features.size());
      REQUIRE(f != nullptr);
      INFO("position " << f->position << " peak " << f->peak);
      CHECK(distance(f->position, vertex) < 0.3);
      CHECK(std::abs(f->opening_angle() - radians(opening)) < radians(1.0));
      // The rays point along the arms (either order).
      const double d0 = f->lines[0].direction_angle(), d1 = f->lines[1].direction_angle();
      auto same = [](double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)) < radians(1.0); };
      CHECK(((same(d0, radians(first_arm)) && same(d1, radians(first_arm + opening))) ||
             (same(d1, radians(first_arm)) && same(d0, radians(first_arm + opening)))));
      // One feature per corner: the flares of c2 merge into it.
      int near = 0;
      for (const auto& other : features) near += distance(other.position, vertex) < 3.0;
      CHECK(near == 1);
    }
  }
}

TEST_CASE("scene tensor locates T-junctions and crossings at the meeting point of their lines") {
  const cv::Point2d junction(23.62, 24.41);
  for (double top : {0.0, 35.0, 110.0}) {
    for (double stem : {60.0, 90.0, 130.0}) {
      SECTION("T-junction top " + std::to_string(int(top)) + " stem " + std::to_string(int(stem))) {
        // Below the top line: 0.5; the part between its right arm and the stem: 0.9.
        const cv::Mat image = scenes::render({48, 48}, 0.2,
                                             {scenes::wedge(junction, radians(top), kPi, 0.5),
                                              scenes::wedge(junction, radians(top), radians(stem), 0.9)});
        const SceneTensorFeatures features = detect_scene_tensor_features(image);
        const SceneTensorFeature* f = closest(features, junction);
        REQUIRE(f != nullptr);
        INFO("position " << f->position);
        CHECK(distance(f->position, junction) < 0.3);
        // One line is the top (through), the other the stem.
        const double a0 = line_angle(f->lines[0].normal, radians(top)),
                     a1 = line_angle(f->lines[1].normal, radians(top));
        CHECK(std::min(a0, a1) < radians(1.0));
      }
    }
  }
  SECTION("crossing of two straight edges (a checkerboard corner)") {
    for (double angle : {40.0, 90.0, 125.0}) {
      const cv::Mat image = scenes::render({48, 48}, 0.2,
                                           {scenes::wedge(junction, radians(15), radians(angle), 0.8),
                                            scenes::wedge(junction, radians(15 + 180), radians(angle), 0.8)});
      const SceneTensorFeatures features = detect_scene_tensor_features(image);
      const SceneTensorFeature* f = closest(features, junction);
      REQUIRE(f != nullptr);
      INFO("angle " << angle << " position " << f->position);
      CHECK(distance(f->position, junction) < 0.3);
    }
  }
}

TEST_CASE("scene tensor finds no point feature on a straight edge or in a flat image") {
  const cv::Mat edge = scenes::render({40, 40}, 0.2, {scenes::wedge({20.3, 19.8}, radians(20), kPi, 0.8)});
  for (const auto& f : detect_scene_tensor_features(edge)) {
    // Only the image border may end the edge; nothing in the middle.
    CHECK(std::min({f.position.x, f.position.y, 39 - f.position.x, 39 - f.position.y}) < 6.0);
  }
  CHECK(detect_scene_tensor_features(cv::Mat(32, 32, CV_32F, cv::Scalar(0.5))).empty());
}

TEST_CASE("scene tensor line segments carry centre of gravity and covariance along the segment") {
  const cv::Point2d vertex(24.37, 23.71);
  const cv::Mat image = scenes::render({48, 48}, 0.2, {scenes::wedge(vertex, radians(20), radians(90), 0.8)});
  const SceneTensorFeatures features = detect_scene_tensor_features(image);
  const SceneTensorFeature* f = closest(features, vertex);
  REQUIRE(f != nullptr);
  for (const SceneTensorLine& line : f->lines) {
    // The centre lies on its line, on the segment's side of the crossing.
    CHECK(std::abs(line.normal.dot(cv::Vec2d(line.centre.x, line.centre.y)) - line.distance) < 0.5);
    const cv::Vec2d towards(line.centre.x - f->position.x, line.centre.y - f->position.y);
    CHECK(towards.dot(line.direction) > 1.0);
    // The covariance is elongated along the line.
    const double along = line.direction.dot(line.covariance * line.direction);
    const double across = line.normal.dot(line.covariance * line.normal);
    CHECK(along > 3.0 * across);
    CHECK(line.weight > 0.0);
  }
}

TEST_CASE("scene tensor detection rejects bad parameters and images with a clear error") {
  SceneTensorOptions params;
  params.threshold = 1.5;
  CHECK_THROWS_WITH(detect_scene_tensor_features(cv::Mat(8, 8, CV_8U, cv::Scalar(0)), params),
                    Catch::Contains("threshold"));
  CHECK_THROWS_WITH(detect_scene_tensor_features(cv::Mat()), Catch::Contains("empty"));
  CHECK_THROWS_WITH(SceneTensorMoments(cv::Mat(8, 8, CV_32F), SceneTensorWindow{}), Catch::Contains("CV_32FC3"));
  cv::Mat with_nan(16, 16, CV_32F, cv::Scalar(0.5));
  with_nan.at<float>(7, 9) = std::nanf("");
  CHECK_THROWS_WITH(detect_scene_tensor_features(with_nan), Catch::Contains("non-finite"));
  // Images smaller than the window are valid and hold no feature.
  CHECK(detect_scene_tensor_features(cv::Mat(3, 2, CV_8U, cv::Scalar(7))).empty());
}

TEST_CASE("scene tensor corners stay within 0.3 px under mild image noise") {
  const cv::Point2d vertex(24.37, 23.71);
  cv::RNG rng(11);
  for (double opening : {45.0, 90.0, 135.0}) {
    cv::Mat image = scenes::render({48, 48}, 0.2, {scenes::wedge(vertex, radians(40), radians(opening), 0.8)}, 4);
    cv::Mat noise(image.size(), CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.01);  // SNR 60 on the 0.6 step
    image += noise;
    const SceneTensorFeatures features = detect_scene_tensor_features(image);
    const SceneTensorFeature* f = closest(features, vertex);
    REQUIRE(f != nullptr);
    INFO("opening " << opening << " position " << f->position);
    CHECK(distance(f->position, vertex) < 0.3);
    CHECK(std::abs(f->opening_angle() - radians(opening)) < radians(2.0));
  }
}
