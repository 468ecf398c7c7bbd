// The detection on a grid of step 2 (the default) against every pixel analysed
// (grid_step 1), the response bound, and the detector's reused buffers.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "visatec/features/scene_tensor.hpp"

using namespace visatec::features;

namespace {

// Dense random anti-aliased polygons with mild noise: many corners a few pixels apart.
cv::Mat polygon_scene(cv::Size size, int polygons, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat out(size, CV_8U, cv::Scalar(90));
  for (int n = 0; n < polygons; ++n) {
    std::vector<cv::Point> polygon;
    // One draw a statement: a call's arguments are evaluated in an unspecified
    // order (gcc right to left, clang left to right), and the scene must not
    // depend on the compiler. y first: the scene the shares below were measured on.
    const int y = rng.uniform(0, size.height);
    const int x = rng.uniform(0, size.width);
    const cv::Point centre(x, y);
    const int corners = rng.uniform(3, 7), radius = rng.uniform(6, 40);
    for (int k = 0; k < corners; ++k) {
      const double angle = 2 * CV_PI * (k + rng.uniform(0.0, 0.7)) / corners;
      polygon.push_back(centre + cv::Point(int(radius * std::cos(angle)), int(radius * std::sin(angle))));
    }
    cv::fillPoly(out, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(rng.uniform(20, 235)), cv::LINE_AA);
  }
  cv::Mat noise(out.size(), CV_16S);
  rng.fill(noise, cv::RNG::NORMAL, 0, 2);
  cv::Mat noisy;
  cv::add(out, noise, noisy, cv::noArray(), CV_8U);
  return noisy;
}

// Share of `features` with a feature of `reference` at the same position (1e-6 px).
double share_found(const SceneTensorFeatures& features, const SceneTensorFeatures& reference) {
  if (features.empty()) return 1.0;
  int found = 0;
  for (const auto& f : features)
    for (const auto& r : reference)
      if (std::hypot(f.position.x - r.position.x, f.position.y - r.position.y) < 1e-6) {
        ++found;
        break;
      }
  return double(found) / double(features.size());
}

}  // namespace

TEST_CASE("a grid of step 2 finds the features of every pixel analysed, at the same full-resolution peaks") {
  for (const std::uint64_t seed : {7u, 1234u}) {
    const cv::Mat image = polygon_scene({256, 192}, 70, seed);
    SceneTensorOptions every_pixel;
    every_pixel.grid_step = 1;
    SceneTensorOptions grid;  // default: step 2
    REQUIRE(grid.grid_step == 2);
    SceneTensorMaps full_maps;
    const SceneTensorFeatures reference = detect_scene_tensor_features(image, every_pixel, &full_maps);
    const SceneTensorFeatures features = detect_scene_tensor_features(image, grid);
    INFO("seed " << seed << ": step 1 " << reference.size() << " features, step 2 " << features.size());
    REQUIRE(reference.size() > 100);
    // Measured 98-100 % on OpenCV's sample photographs. A missed feature is a peak
    // that no grid pixel climbs to: one just above the threshold whose grid
    // neighbours all lie below it, or a weak peak beside a stronger one.
    CHECK(share_found(reference, features) >= 0.95);
    CHECK(share_found(features, reference) >= 0.95);
    double strongest = 0.0;
    for (const auto& f : reference) strongest = std::max(strongest, f.response);
    SceneTensorFeatures clear;  // well above the threshold
    for (const auto& f : reference)
      if (f.response >= 1.25 * every_pixel.threshold * strongest) clear.push_back(f);
    CHECK(share_found(clear, features) >= 0.98);
    // Every peak of the grid detection is a 3x3 peak of the full-resolution response.
    for (const auto& f : features) {
      const float r = full_maps.response.at<float>(f.peak);
      CHECK(f.response == Approx(r).epsilon(1e-4));
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const cv::Point q = f.peak + cv::Point(dx, dy);
          if (q.x < 0 || q.y < 0 || q.x >= image.cols || q.y >= image.rows || (!dx && !dy)) continue;
          CHECK(full_maps.response.at<float>(q) <= r * (1 + 1e-4));
        }
    }
  }
}

TEST_CASE("the maps of a grid of step 2 have the image size and hold the analysed values") {
  const cv::Mat image = polygon_scene({101, 77}, 12, 99);  // odd sizes
  SceneTensorMaps maps;
  const SceneTensorFeatures features = detect_scene_tensor_features(image, {}, &maps);
  REQUIRE(maps.response.size() == image.size());
  REQUIRE(maps.rank.size() == image.size());
  REQUIRE(maps.norm.size() == image.size());
  for (const auto& f : features) CHECK(maps.response.at<float>(f.peak) == Approx(f.response).epsilon(1e-6));
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3f c = maps.rank.at<cv::Vec3f>(y, x);
      if (c == cv::Vec3f()) continue;
      CHECK(c[0] + c[1] + c[2] == Approx(1.0).margin(1e-5));
      CHECK(maps.response.at<float>(y, x) == Approx(c[1] * maps.norm.at<float>(y, x)).epsilon(1e-5));
    }
}

TEST_CASE("the response bound is the largest c2 for s2 / s1 <= rho") {
  CHECK(rank_measure_c2_bound(0.0f) == 0.0f);
  CHECK(rank_measure_c2_bound(1.0f) == Approx(1.0f));
  CHECK(rank_measure_c2_bound(0.5f) == Approx(2.0 / 3.0));  // rank two: rho / (1 - rho + rho^2)
  CHECK(rank_measure_c2_bound(0.1f) == Approx(2 * 0.1 * 0.81 / 1.002));  // s3 = s2 gives the most
  std::mt19937 random(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double tightest = 1.0;
  for (int n = 0; n < 200000; ++n) {
    const double s2 = unit(random), s3 = s2 * unit(random);
    const double c2 = rank_measure(1.0, s2, s3).c2;
    const double bound = rank_measure_c2_bound(float(s2));
    REQUIRE(c2 <= bound + 1e-6);
    tightest = std::min(tightest, bound - c2);
  }
  CHECK(tightest < 1e-3);  // reached: the bound is the maximum, not just an upper bound
  // Monotone, so a bound on s2 / s1 gives a bound on c2.
  for (int k = 1; k <= 1000; ++k) CHECK(rank_measure_c2_bound(k / 1000.0f) >= rank_measure_c2_bound((k - 1) / 1000.0f));
}

TEST_CASE("a detector reused across images of different sizes gives the results of a fresh one") {
  const cv::Mat first = polygon_scene({160, 120}, 25, 3), second = polygon_scene({97, 131}, 20, 4);
  SceneTensorDetector detector;
  const SceneTensorFeatures a = detector.detect(first);
  const SceneTensorFeatures b = detector.detect(second);
  const SceneTensorFeatures again = detector.detect(first);
  REQUIRE(!a.empty());
  REQUIRE(a.size() == again.size());
  for (std::size_t n = 0; n < a.size(); ++n) {
    CHECK(a[n].position == again[n].position);
    CHECK(a[n].response == again[n].response);
  }
  const SceneTensorFeatures fresh = detect_scene_tensor_features(second);
  REQUIRE(b.size() == fresh.size());
  for (std::size_t n = 0; n < b.size(); ++n) CHECK(b[n].position == fresh[n].position);
  CHECK_THROWS_WITH(SceneTensorDetector([] {
                      SceneTensorOptions p;
                      p.grid_step = 0;
                      return p;
                    }()),
                    Catch::Contains("grid_step"));
}
