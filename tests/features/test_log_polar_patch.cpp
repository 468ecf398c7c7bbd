#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "feature_option_checks.hpp"
#include "point_feature_test_images.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/features/features_nodes.hpp"
#include "visatec/features/log_polar_patch.hpp"

using namespace visatec;
using namespace visatec::features;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr int kSize = 81;  // centre pixel 40
const cv::Point2d kCentre(40, 40);

Keypoint at(cv::Point2d p) {
  Keypoint k;
  k.position = p;
  return k;
}
}  // namespace

TEST_CASE("Log-polar patch of a radial Gaussian samples the closed form and has only angular frequency 0") {
  const double s = 5.0;
  const cv::Mat image = test_images::blob_image({kSize, kSize}, {{40, 40, s, 1.0}}, 0.0);
  LogPolarSampler sampler;  // 32 x 32, radii 1..16
  const auto patch = sampler.sample(image, at(kCentre));
  REQUIRE(patch.samples.size() == cv::Size(32, 32));
  for (int i = 0; i < 32; ++i) {
    const double r = sampler.grid().radius(i);
    const double expected = std::exp(-r * r / (2 * s * s));
    for (int j = 0; j < 32; j += 5) CHECK(patch.samples.at<double>(i, j) == Approx(expected).margin(2e-3));
  }
  CHECK(sampler.grid().radius(0) == Approx(1.0));
  CHECK(sampler.grid().radius(31) == Approx(16.0));
  // Constant along each row: all spectral energy in column 0.
  double off_axis = 0, total = 0;
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 32; ++j) {
      const double m = patch.magnitude.at<double>(i, j);
      total += m * m;
      if (j != 0) off_axis += m * m;
    }
  CHECK(off_axis < 1e-5 * total);
  // The DC term is the sum of the samples (unnormalised forward DFT).
  CHECK(patch.spectrum.at<cv::Vec2d>(0, 0)[0] == Approx(cv::sum(patch.samples)[0]).epsilon(1e-12));
}

TEST_CASE("Log-polar descriptor is unchanged by a 90 degree rotation and within 5% under 30 degrees") {
  const cv::Mat image = test_images::asymmetric_blobs(kSize);
  for (const auto source : {LogPolarSource::Grey, LogPolarSource::Edge}) {
    LogPolarSampler sampler;
    const cv::Mat prepared = LogPolarSampler::source_image(image, source, 1.0);
    const auto reference = sampler.sample(prepared, at(kCentre));
    // cv::rotate is exact; the centre pixel stays put.
    cv::Mat turned;
    cv::rotate(image, turned, cv::ROTATE_90_CLOCKWISE);
    const auto quarter = sampler.sample(LogPolarSampler::source_image(turned, source, 1.0), at(kCentre));
    CHECK(descriptor_distance(reference.magnitude, quarter.magnitude) < 1e-5);
    const auto thirty =
        sampler.sample(LogPolarSampler::source_image(test_images::rotated(image, kCentre, kPi / 6), source, 1.0),
                       at(kCentre));
    const double d30 = descriptor_distance(reference.magnitude, thirty.magnitude);
    CHECK(d30 < 0.05);
    // ...while the raw samples do change (the invariance is the spectrum's).
    CHECK(descriptor_distance(reference.samples, thirty.samples) > 0.1);
  }
}

TEST_CASE("Log-polar circular correlation recovers rotation and scale from the kept spectra") {
  // Small blobs: the radial axis is not periodic, so a pattern dominated by one
  // wide central blob (a radial trend) pins the radial peak at zero shift.
  const cv::Mat image = test_images::blob_image({kSize, kSize}, {{45, 38, 2.0, 0.5},
                                                                 {34, 46, 2.5, 0.4},
                                                                 {33, 33, 1.5, -0.3},
                                                                 {42, 50, 2.0, 0.3},
                                                                 {52, 44, 3.0, 0.3},
                                                                 {28, 40, 2.0, 0.3}});
  LogPolarGrid grid;
  grid.radial_samples = 48;
  grid.angular_samples = 64;
  grid.min_radius = 2.0;
  grid.max_radius = 20.0;
  LogPolarSampler sampler(grid);
  const auto prototype = sampler.sample(image, at(kCentre));
  const auto same = sampler.rotation_scale(prototype, prototype);
  CHECK(same.rotation == Approx(0.0).margin(1e-9));
  CHECK(same.scale == Approx(1.0));
  CHECK(same.peak == Approx(1.0));
  for (const auto& [angle, scale] : {std::pair{kPi / 6, 1.0}, std::pair{-kPi / 4, 1.0}, std::pair{0.5, 1.25}, std::pair{0.3, 0.8}}) {
    const auto query = sampler.sample(test_images::rotated(image, kCentre, angle, scale), at(kCentre));
    const auto estimate = sampler.rotation_scale(query, prototype);
    CHECK(estimate.rotation == Approx(angle).margin(2.0 * kPi / 64));
    CHECK(estimate.scale == Approx(scale).epsilon(0.05));
  }
  LogPolarSampler other(LogPolarGrid{});
  CHECK_THROWS_WITH(other.rotation_scale(prototype, prototype), Catch::Contains("do not come from this grid"));
}

TEST_CASE("Log-polar samplers plan FFTW safely from several threads") {
  const cv::Mat image = test_images::asymmetric_blobs(kSize);
  const auto reference = LogPolarSampler().sample(image, at(kCentre));
  std::vector<double> distances(6, 1.0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 6; ++t)
    threads.emplace_back([&, t] {
      for (int repeat = 0; repeat < 20; ++repeat) {
        LogPolarSampler sampler;  // plan and destroy concurrently
        distances[t] = descriptor_distance(reference.magnitude, sampler.sample(image, at(kCentre)).magnitude);
      }
    });
  for (auto& thread : threads) thread.join();
  for (double d : distances) CHECK(d == 0.0);
}

TEST_CASE("Log-polar grid parameters are checked") {
  LogPolarGrid bad;
  bad.max_radius = 0.5;
  CHECK_THROWS_WITH(LogPolarSampler(bad), Catch::Contains("min_radius < max_radius"));
  bad = {};
  bad.angular_samples = 2;
  CHECK_THROWS_AS(LogPolarSampler(bad), std::invalid_argument);
}

TEST_CASE("features.LogPolarPatch node samples one patch per keypoint and rejects bad images") {
  Registry registry;
  register_features_nodes(registry);
  testing::NodeHarness node(registry, "features.LogPolarPatch",
                            {{"radial_samples", std::int64_t(16)}, {"angular_samples", std::int64_t(24)},
                             {"source", std::string("edge")}});
  cv::Mat image8;
  test_images::asymmetric_blobs(kSize).convertTo(image8, CV_8U, 255.0);
  node.set_input("image", image8);
  node.set_input("keypoints", Keypoints{at({40, 40}), at({30.5, 45.25}), at({2, 3})});
  node.process();
  const auto& patches = node.output<LogPolarPatches>("patches");
  REQUIRE(patches.patches.size() == 3);
  CHECK(patches.source == LogPolarSource::Edge);
  CHECK(patches.grid.angular_samples == 24);
  CHECK(patches.patches[1].keypoint.position.x == 30.5);
  CHECK(patches.patches[1].samples.size() == cv::Size(24, 16));
  CHECK(patches.patches[1].spectrum.type() == CV_64FC2);
  CHECK(cv::norm(patches.patches[2].magnitude) > 0);  // near the border: mirrored, still defined

  node.set_input("image", cv::Mat());
  CHECK_THROWS_WITH(node.process(), Catch::Contains("features.LogPolarPatch") && Catch::Contains("empty"));
  node.set_input("image", cv::Mat(10, 10, CV_16S, cv::Scalar(0)));
  CHECK_THROWS_WITH(node.process(), Catch::Contains("unsupported image depth 16S"));
  const auto problems = test_checks::parameter_problems("features.LogPolarPatch", {"max_radius: 4.0", "min_radius: 5.0"});
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].where.line == test_checks::kFirstParamLine);
  CHECK_THAT(problems[0].message, Catch::Contains("'max_radius': must exceed min_radius"));
}
