#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <fstream>

#include "support/scratch_files.hpp"
#include "synthetic_views.hpp"
#include "visatec/features/point_feature_input.hpp"
#include "visatec/knowledge/database_file.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/pose/similarity_2d.hpp"
#include "visatec/pose/two_d_estimator.hpp"

using namespace visatec;
using namespace visatec::pose;
namespace fs = std::filesystem;

namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr int kWidth = 160, kHeight = 120;

std::vector<knowledge::LabelledView> three_views() {
  return {test::synthetic_view(0, 20 * kDegree, 0, kWidth, kHeight, 31),
          test::synthetic_view(1, 0, 90 * kDegree, kWidth, kHeight, 41),
          test::synthetic_view(2, 0, 30 * kDegree, kWidth, kHeight, 53)};
}

const TwoDEstimator& trained() {
  static const auto estimator = [] {
    auto e = std::make_unique<TwoDEstimator>("pattern");
    e->train(three_views());
    return e;
  }();
  return *estimator;
}

}  // namespace

TEST_CASE("2D: trains on the view nearest theta = 0, the same in one run or several, or on a given view") {
  const auto views = three_views();
  CHECK(trained().trained_views() == 1);
  CHECK(trained().trained_view_id() == 2);  // theta 0, the smaller phi
  TwoDEstimator in_runs("pattern");
  in_runs.train({views[0]});
  CHECK(in_runs.trained_view_id() == 0);
  in_runs.train({views[1]});
  CHECK(in_runs.trained_view_id() == 1);
  in_runs.train({views[2]});
  CHECK(in_runs.trained_view_id() == 2);
  in_runs.train({views[0]});
  CHECK(in_runs.trained_view_id() == 2);
  TwoDEstimatorOptions options;
  options.view_id = 0;
  TwoDEstimator given("pattern", options);
  given.train(views);
  CHECK(given.trained_view_id() == 0);
  CHECK(given.trained_label().theta == Approx(20 * kDegree));
}

TEST_CASE("2D: the descriptor of a point does not change when the image turns about it") {
  const cv::Mat image = test::polygon_pattern(kWidth, kHeight, 53);
  const TwoDEstimatorOptions options;
  const TwoDFeatures a = two_d_features(features::to_grey_double(image, "test"), options);
  const cv::Point2d centre(79.5, 59.5);
  const double alpha = 90 * kDegree;  // a quarter turn moves pixels onto pixels
  const TwoDFeatures b = two_d_features(features::to_grey_double(test::turned(image, centre, alpha), "test"), options);
  REQUIRE(a.positions.size() > 10);
  // Points near the border see it differently once turned (the mirrored border,
  // the multivector's periodic FFT): most points, not all, keep their descriptor.
  std::size_t compared = 0, kept = 0;
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    const cv::Point2d d = a.positions[i] - centre;
    const cv::Point2d moved = centre + cv::Point2d(-d.y, d.x);  // x toward y by 90 deg
    for (std::size_t j = 0; j < b.positions.size(); ++j) {
      if (cv::norm(b.positions[j] - moved) > 0.3) continue;
      ++compared;
      kept += (a.descriptors.row(Eigen::Index(i)) - b.descriptors.row(Eigen::Index(j))).norm() < 0.05;
      CHECK(std::abs(std::remainder(b.directions[j] - a.directions[i] - alpha, 2 * M_PI)) < 1 * kDegree);
    }
  }
  CHECK(compared > 10);
  CHECK(kept >= 0.8 * compared);
}

TEST_CASE("2D: the trained view returns its labels, no rotation and the reference point") {
  const auto views = three_views();
  const auto& view = views[2];
  const ObjectHypotheses h = trained().estimate(view.image, view.camera, 5);
  REQUIRE_FALSE(h.empty());
  const ObjectHypothesis& best = h.ranked.front();
  CHECK(best.algorithm == "two_d");
  CHECK(best.theta == view.label.theta);
  CHECK(best.phi == Approx(view.label.phi));
  CHECK(std::abs(best.alpha) < 0.1 * kDegree);
  CHECK(best.u == Approx(view.camera.cx()).margin(0.1));
  CHECK(best.v == Approx(view.camera.cy()).margin(0.1));
  CHECK(best.confidence > 0.9);
  CHECK((best.cMo.translation - view.cMo.translation).norm() < 1e-3);
  CHECK(Eigen::AngleAxisd(best.cMo.rotation_matrix().transpose() * view.cMo.rotation_matrix()).angle() < 0.1 * kDegree);
}

TEST_CASE("2D: an image turned and shifted by a known amount gives that rotation and position") {
  const auto views = three_views();
  const auto& view = views[2];
  for (double alpha_deg : {30.0, -75.0, 160.0}) {
    CAPTURE(alpha_deg);
    const double alpha = alpha_deg * kDegree;
    cv::Mat image = test::turned(view.image, test::principal_point(view.camera), alpha);
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 7, 0, 1, -5);
    cv::warpAffine(image, image, shift, image.size());
    const ObjectHypotheses h = trained().estimate(image, view.camera, 5);
    REQUIRE_FALSE(h.empty());
    const ObjectHypothesis& best = h.ranked.front();
    CHECK(std::abs(std::remainder(best.alpha - alpha, 2 * M_PI)) < 0.5 * kDegree);
    CHECK(best.u == Approx(view.camera.cx() + 7).margin(0.5));
    CHECK(best.v == Approx(view.camera.cy() - 5).margin(0.5));
    CHECK(best.confidence > 0.5);
  }
  // Another pattern fits worse than the trained one.
  const cv::Mat other = test::polygon_pattern(kWidth, kHeight, 999);
  const ObjectHypotheses h = trained().estimate(other, view.camera, 5);
  CHECK((h.empty() || h.ranked.front().confidence < 0.3));
}

TEST_CASE("2D: a saved and loaded database gives identical estimates; a broken one is a clear error") {
  const auto dir = test::scratch_folder("pose/two_d_" + std::to_string(::getpid()));
  const fs::path file = dir / "two_d.db";
  trained().save(file);
  TwoDEstimator loaded("pattern");
  loaded.load(file);
  CHECK(loaded.trained_view_id() == trained().trained_view_id());
  CHECK(loaded.trained_points() == trained().trained_points());
  const auto views = three_views();
  const cv::Mat query = test::turned(views[2].image, test::principal_point(views[2].camera), 12 * kDegree);
  const ObjectHypotheses a = trained().estimate(query, views[2].camera, 5);
  const ObjectHypotheses b = loaded.estimate(query, views[2].camera, 5);
  REQUIRE(a.ranked.size() == b.ranked.size());
  REQUIRE_FALSE(a.empty());
  for (std::size_t i = 0; i < a.ranked.size(); ++i) {
    CHECK(a.ranked[i].alpha == b.ranked[i].alpha);
    CHECK(a.ranked[i].u == b.ranked[i].u);
    CHECK(a.ranked[i].v == b.ranked[i].v);
    CHECK(a.ranked[i].confidence == b.ranked[i].confidence);
    CHECK(a.ranked[i].cMo.to_array() == b.ranked[i].cMo.to_array());
  }
  loaded.save(dir / "again.db");
  CHECK(test::read_file(file) == test::read_file(dir / "again.db"));

  const std::string bytes = test::read_file(file);
  TwoDEstimator e("pattern");
  std::string corrupt = bytes;
  corrupt[corrupt.size() - 20] ^= 0x21;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << corrupt;
  CHECK_THROWS_WITH(e.load(file), Catch::Contains(file.string()) && Catch::Contains("checksum"));
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  CHECK_THROWS_WITH(e.load(file), Catch::Contains(file.string()) && Catch::Contains("truncated"));
  CHECK(e.trained_views() == 0);
}

TEST_CASE("two_d: a database whose Harris options are outside their ranges is refused naming the file") {
  // nms_radius 22020 (a fuzzed database) made OpenCV fill a 1.9 GB structuring element.
  const auto dir = test::scratch_folder("pose/two_d_harris_range_" + std::to_string(::getpid()));
  const auto file = dir / "two_d.db";
  TwoDEstimator e("pattern");
  for (const std::uint32_t nms_radius : {22020u, 0u}) {
    knowledge::DatabaseWriter w;
    w.text("pattern");
    for (double x : {1.0, 2.0, 0.04, 0.01}) w.f64(x);
    for (std::uint32_t x : {nms_radius, 1u, 100u, 0u, 3u}) w.u32(x);
    knowledge::write_database(file, e.name(), e.database_version(), w);
    CHECK_THROWS_WITH(e.load(file), Catch::Contains(file.string()) && Catch::Contains("nms_radius") &&
                                        Catch::Contains("outside 1"));
  }
  CHECK(e.trained_views() == 0);
}

TEST_CASE("two_d: a database whose structure multivector options are outside their ranges is refused naming the file") {
  // A negative orientation_sigma (a fuzzed database) made the first estimate throw std::invalid_argument.
  const auto dir = test::scratch_folder("pose/two_d_multivector_range_" + std::to_string(::getpid()));
  const auto file = dir / "two_d.db";
  TwoDEstimator e("pattern");
  for (const double orientation_sigma : {-1.0, 21.0}) {
    knowledge::DatabaseWriter w;
    w.text("pattern");
    for (double x : {1.0, 2.0, 0.04, 0.01}) w.f64(x);
    for (std::uint32_t x : {3u, 1u, 100u, 0u, 3u}) w.u32(x);
    w.u32(1);
    w.f64(2.0);  // one invariant scale
    for (double x : {1.0, 2.0, orientation_sigma, 5e-4, 2.0}) w.f64(x);
    knowledge::write_database(file, e.name(), e.database_version(), w);
    CHECK_THROWS_WITH(e.load(file), Catch::Contains(file.string()) && Catch::Contains("orientation_sigma") &&
                                        Catch::Contains("outside 0"));
  }
  CHECK(e.trained_views() == 0);
}

TEST_CASE("the least-squares similarity fit recovers a known similarity, and with scale fixed the rigid part") {
  const Similarity2D truth{1.3, 0.7, {12.0, -4.0}};
  std::vector<std::pair<cv::Point2d, cv::Point2d>> pairs;
  for (const cv::Point2d p : {cv::Point2d(0, 0), cv::Point2d(10, 2), cv::Point2d(-3, 8), cv::Point2d(5, -6)})
    pairs.emplace_back(p, truth.apply(p));
  double rms = 1;
  const Similarity2D fit = fit_similarity(pairs, true, &rms);
  CHECK(fit.scale == Approx(1.3));
  CHECK(fit.angle == Approx(0.7));
  CHECK(fit.translation.x == Approx(12.0));
  CHECK(fit.translation.y == Approx(-4.0));
  CHECK(rms == Approx(0).margin(1e-9));
  const Similarity2D rigid = fit_similarity(pairs, false, &rms);
  CHECK(rigid.scale == 1.0);
  CHECK(rigid.angle == Approx(0.7));
  CHECK(rms > 1.0);  // the scale is not explained
}
