#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <fstream>

#include "support/scratch_files.hpp"
#include "synthetic_views.hpp"
#include "visatec/features/point_feature_input.hpp"
#include "visatec/knowledge/database_file.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/pose/log_polar_estimator.hpp"

using namespace visatec;
using namespace visatec::pose;
namespace fs = std::filesystem;

namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr int kWidth = 160, kHeight = 120;

std::vector<knowledge::LabelledView> two_views() {
  return {test::synthetic_view(0, 10 * kDegree, 30 * kDegree, kWidth, kHeight, 11),
          test::synthetic_view(1, 30 * kDegree, 120 * kDegree, kWidth, kHeight, 23)};
}

const LogPolarEstimator& trained() {
  static const auto estimator = [] {
    auto e = std::make_unique<LogPolarEstimator>("pattern");
    e->train(two_views());
    return e;
  }();
  return *estimator;
}

}  // namespace

TEST_CASE("log-polar: the circular correlation recovers a known rotation and scale of a patch") {
  const cv::Mat image = test::polygon_pattern(kWidth, kHeight, 5);
  const cv::Point2d centre(80, 60);
  const features::LogPolarGrid grid{16, 32, 1.5, 20.0};
  features::LogPolarSampler sampler(grid);
  const cv::Mat grey = features::LogPolarSampler::source_image(image, features::LogPolarSource::Grey, 1.0);
  // Rotation by three angular steps and scale by two radial steps: the patch shifts by whole samples.
  const double rotation = 3 * 2 * M_PI / grid.angular_samples, scale = std::exp(2 * grid.log_radius_step());
  const cv::Mat moved = features::LogPolarSampler::source_image(test::turned(image, centre, rotation, scale),
                                                                features::LogPolarSource::Grey, 1.0);
  Keypoint k;
  k.position = centre;
  cv::Mat stored;
  sampler.sample(grey, k).samples.convertTo(stored, CV_32F);  // as the database keeps it
  const features::LogPolarPatch prototype = log_polar_patch_from_samples(stored);
  const features::LogPolarRotationScale found = sampler.rotation_scale(sampler.sample(moved, k), prototype);
  CHECK(found.rotation == Approx(rotation).margin(1.5 * kDegree));
  CHECK(found.scale == Approx(scale).epsilon(0.04));
  CHECK(found.peak > 0.3);
}

TEST_CASE("log-polar: the descriptor is invariant to a circular shift of the patch along its angle") {
  const cv::Mat image = test::polygon_pattern(kWidth, kHeight, 7);
  features::LogPolarSampler sampler(LogPolarEstimatorOptions{}.grid);
  Keypoint k;
  k.position = {75.3, 58.6};
  const features::LogPolarPatch patch = sampler.sample(features::to_grey_double(image, "test"), k);
  cv::Mat shifted;
  const int shift = 7;
  cv::hconcat(patch.samples.colRange(shift, patch.samples.cols), patch.samples.colRange(0, shift), shifted);
  const features::LogPolarPatch rebuilt = log_polar_patch_from_samples(shifted);
  cv::Mat parts[2], magnitude;
  cv::split(rebuilt.spectrum, parts);
  cv::magnitude(parts[0], parts[1], magnitude);
  const LogPolarEstimatorOptions options;
  const Eigen::VectorXf a = log_polar_descriptor(patch.magnitude, options);
  const Eigen::VectorXf b = log_polar_descriptor(magnitude, options);
  CHECK(a.norm() == Approx(1).epsilon(1e-5));
  CHECK(a.sum() == Approx(0).margin(1e-4));
  CHECK(a.dot(b) == Approx(1).epsilon(1e-5));
  // And it tells two different places apart.
  Keypoint other;
  other.position = {60.0, 50.0};
  CHECK(a.dot(log_polar_descriptor(sampler.sample(features::to_grey_double(image, "test"), other).magnitude, options)) <
        0.95);
}

TEST_CASE("log-polar: a training view returns its own labels, position and no rotation") {
  const auto views = two_views();
  REQUIRE(trained().prototypes() > 20);
  for (const auto& view : views) {
    const ObjectHypotheses h = trained().estimate(view.image, view.camera, 5);
    REQUIRE_FALSE(h.empty());
    const ObjectHypothesis& best = h.ranked.front();
    CHECK(best.algorithm == "log_polar");
    CHECK(best.object == "pattern");
    CHECK(std::abs(best.theta - view.label.theta) < 0.5 * kDegree);
    CHECK(std::abs(best.phi - view.label.phi) < 0.5 * kDegree);
    CHECK(std::abs(best.alpha) < 0.5 * kDegree);
    CHECK(best.scale == Approx(1).epsilon(0.02));
    CHECK(std::hypot(best.u - view.camera.cx(), best.v - view.camera.cy()) < 1.0);
    CHECK(best.confidence > 0.3);
    CHECK(best.confidence <= 1.0);
    // cMo: the training pose.
    CHECK((best.cMo.translation - view.cMo.translation).norm() < 0.01);
    CHECK(Eigen::AngleAxisd(best.cMo.rotation_matrix().transpose() * view.cMo.rotation_matrix()).angle() <
          1 * kDegree);
  }
}

TEST_CASE("log-polar: a turned and shifted training view gives the rotation and the new position") {
  const auto views = two_views();
  const auto& view = views[0];
  const double alpha = 40 * kDegree;
  cv::Mat image = test::turned(view.image, test::principal_point(view.camera), alpha);
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 9, 0, 1, -6);
  cv::warpAffine(image, image, shift, image.size());
  const ObjectHypotheses h = trained().estimate(image, view.camera, 5);
  REQUIRE_FALSE(h.empty());
  const ObjectHypothesis& best = h.ranked.front();
  CHECK(std::abs(best.theta - view.label.theta) < 0.5 * kDegree);
  CHECK(std::abs(best.phi - view.label.phi) < 0.5 * kDegree);
  CHECK(std::abs(std::remainder(best.alpha - alpha, 2 * M_PI)) < 1.0 * kDegree);
  CHECK(best.u == Approx(view.camera.cx() + 9).margin(1.5));
  CHECK(best.v == Approx(view.camera.cy() - 6).margin(1.5));
}

TEST_CASE("log-polar: a saved and loaded database gives identical estimates") {
  const auto dir = test::scratch_folder("pose/log_polar_" + std::to_string(::getpid()));
  trained().save(dir / "log_polar.db");
  LogPolarEstimator loaded("pattern");
  loaded.load(dir / "log_polar.db");
  CHECK(loaded.trained_views() == 2);
  CHECK(loaded.prototypes() == trained().prototypes());
  const auto views = two_views();
  const cv::Mat query = test::turned(views[1].image, test::principal_point(views[1].camera), -25 * kDegree, 1.1);
  const ObjectHypotheses a = trained().estimate(query, views[1].camera, 5);
  const ObjectHypotheses b = loaded.estimate(query, views[1].camera, 5);
  REQUIRE(a.ranked.size() == b.ranked.size());
  REQUIRE_FALSE(a.empty());
  for (std::size_t i = 0; i < a.ranked.size(); ++i) {
    CHECK(a.ranked[i].theta == b.ranked[i].theta);
    CHECK(a.ranked[i].phi == b.ranked[i].phi);
    CHECK(a.ranked[i].alpha == b.ranked[i].alpha);
    CHECK(a.ranked[i].u == b.ranked[i].u);
    CHECK(a.ranked[i].confidence == b.ranked[i].confidence);
    CHECK(a.ranked[i].cMo.to_array() == b.ranked[i].cMo.to_array());
  }
  // Saving again gives the same bytes.
  loaded.save(dir / "again.db");
  CHECK(test::read_file(dir / "log_polar.db") == test::read_file(dir / "again.db"));
  // Another object's database is refused.
  LogPolarEstimator other("milk_carton");
  CHECK_THROWS_WITH(other.load(dir / "log_polar.db"), Catch::Contains("was trained on 'pattern'"));
}

TEST_CASE("log-polar: a corrupt or truncated database is a clear error naming the file") {
  const auto dir = test::scratch_folder("pose/log_polar_corrupt_" + std::to_string(::getpid()));
  const fs::path file = dir / "log_polar.db";
  trained().save(file);
  const std::string bytes = test::read_file(file);
  LogPolarEstimator e("pattern");
  {
    std::string corrupt = bytes;
    corrupt[corrupt.size() / 2] ^= 0x55;
    std::ofstream(file, std::ios::binary | std::ios::trunc) << corrupt;
    CHECK_THROWS_AS(e.load(file), knowledge::KnowledgeError);
    CHECK_THROWS_WITH(e.load(file), Catch::Contains(file.string()) && Catch::Contains("checksum"));
  }
  {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 100);
    CHECK_THROWS_WITH(e.load(file), Catch::Contains(file.string()) && Catch::Contains("truncated"));
  }
  CHECK_THROWS_WITH(e.load(dir / "missing.db"), Catch::Contains("missing.db"));
  CHECK(e.trained_views() == 0);  // nothing half-loaded
}

TEST_CASE("log-polar: a database whose frequency count would overflow is refused naming the file") {
  // angular_frequencies 2^30 + 1 (a fuzzed database): 2 * n - 1 overflowed int in the check itself (UBSan).
  const auto dir = test::scratch_folder("pose/log_polar_frequencies_" + std::to_string(::getpid()));
  const fs::path file = dir / "log_polar.db";
  LogPolarEstimator e("pattern");
  knowledge::DatabaseWriter w;
  w.text("pattern");
  for (double x : {1.0, 2.0, 0.04, 0.01}) w.f64(x);
  for (std::uint32_t x : {3u, 1u, 100u, 0u, 3u}) w.u32(x);  // Harris
  w.u32(32);
  w.u32(64);
  w.f64(2.0);
  w.f64(20.0);
  w.u32(4);
  w.u32((1u << 30) + 1);  // angular_frequencies
  for (std::uint32_t x : {5u, 3u}) w.u32(x);
  for (double x : {0.5, 1.0, 3.0, 0.1, 0.2, 5.0, 0.1}) w.f64(x);
  knowledge::write_database(file, e.name(), e.database_version(), w);
  CHECK_THROWS_WITH(e.load(file), Catch::Contains(file.string()) && Catch::Contains("angular_frequencies"));
  CHECK(e.trained_views() == 0);
}

TEST_CASE("log-polar: two objects in one image, ranked by location, give one of the first two hypotheses on each") {
  const auto views = two_views();
  LogPolarEstimator estimator("pattern");
  estimator.train(views);
  CHECK(estimator.object_radius() > 10);
  CHECK(estimator.object_radius() < 60);
  cv::Mat pair;
  cv::hconcat(views[0].image, views[1].image, pair);
  const cv::Point2d left(views[0].camera.cx(), views[0].camera.cy()), right = left + cv::Point2d(kWidth, 0);
  auto near = [](const ObjectHypothesis& x, cv::Point2d p) { return std::hypot(x.u - p.x, x.v - p.y) < 2; };

  // By confidence (the default) the hypotheses come best first.
  CHECK_FALSE(estimator.ranks_by_location());
  const ObjectHypotheses plain = estimator.estimate(pair, views[0].camera, 5);
  for (std::size_t k = 1; k < plain.ranked.size(); ++k) CHECK(plain.ranked[k].confidence <= plain.ranked[k - 1].confidence);

  estimator.set_rank_by_location(true);
  const ObjectHypotheses h = estimator.estimate(pair, views[0].camera, 5);
  REQUIRE(h.ranked.size() >= 2);
  CHECK(h.ranked[0].confidence == plain.ranked[0].confidence);
  CHECK(((near(h.ranked[0], left) && near(h.ranked[1], right)) || (near(h.ranked[0], right) && near(h.ranked[1], left))));
  for (const ObjectHypothesis& x : {h.ranked[0], h.ranked[1]})
    CHECK(std::abs(x.theta - (near(x, left) ? views[0] : views[1]).label.theta) < 0.5 * kDegree);
}
