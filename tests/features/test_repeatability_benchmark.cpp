#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "point_feature_test_images.hpp"
#include "visatec/features/harris.hpp"
#include "visatec/features/repeatability.hpp"

using namespace visatec;
using namespace visatec::features;

namespace {
constexpr double kPi = std::numbers::pi;
Keypoint at(double x, double y) { return Keypoint{{x, y}, 1.0, {}}; }
}  // namespace

TEST_CASE("View-change homography: identity, rotation and scale about the centre, tilt about the vertical axis") {
  const cv::Size size(101, 81);  // centre (50, 40)
  const cv::Point2d centre(50, 40);
  CHECK(cv::norm(cv::Mat(view_change_homography(size, {}) - cv::Matx33d::eye())) < 1e-12);
  ViewChange quarter;
  quarter.rotation = kPi / 2;
  const auto h = view_change_homography(size, quarter);
  CHECK(cv::norm(apply_homography(h, centre) - centre) < 1e-9);
  // +x toward +y: (60, 40) -> (50, 50).
  CHECK(cv::norm(apply_homography(h, {60, 40}) - cv::Point2d(50, 50)) < 1e-9);
  ViewChange zoom;
  zoom.scale = 2.0;
  CHECK(cv::norm(apply_homography(view_change_homography(size, zoom), {60, 45}) - cv::Point2d(70, 50)) < 1e-9);
  // View: the vertical centre line stays; the near half (x > centre, sin > 0
  // pushes it away) shrinks toward the centre, in closed form.
  ViewChange tilt;
  tilt.view_angle = kPi / 4;
  const auto v = view_change_homography(size, tilt, 100.0);
  CHECK(cv::norm(apply_homography(v, {50, 10}) - cv::Point2d(50, 10)) < 1e-9);
  const double X = 20, Y = -10, a = kPi / 4, w = 1 + X * std::sin(a) / 100.0;
  CHECK(cv::norm(apply_homography(v, {50 + X, 40 + Y}) - cv::Point2d(50 + X * std::cos(a) / w, 40 + Y / w)) < 1e-9);
  ViewChange bad;
  bad.scale = 0;
  CHECK_THROWS_WITH(view_change_homography(size, bad), Catch::Contains("scale must be positive"));
}

TEST_CASE("Repeatability counts one-to-one repeats within epsilon in the common region") {
  const cv::Size size(100, 100);
  ViewChange change;
  change.rotation = 0.3;
  const auto h = view_change_homography(size, change);
  const Keypoints reference{at(30, 30), at(60, 40), at(45, 70), at(50, 50), at(2, 50)};  // last: in the border
  Keypoints transformed;
  for (const auto& k : reference) transformed.push_back(Keypoint{apply_homography(h, k.position), 1.0, {}});
  const auto exact = count_repeated(reference, size, transformed, size, h, 0.5);
  CHECK(exact.reference == 4);
  CHECK(exact.transformed == 4);
  CHECK(exact.repeated == 4);
  CHECK(exact.rate() == 1.0);
  // Move one by 1 px: it repeats at 1.5 but not at 0.5.
  transformed[1].position.x += 1.0;
  CHECK(count_repeated(reference, size, transformed, size, h, 0.5).repeated == 3);
  CHECK(count_repeated(reference, size, transformed, size, h, 1.5).repeated == 4);
  // Two detections at one place repeat one point only; the rate uses the smaller count.
  Keypoints doubled{transformed[0], transformed[0]};
  const auto one = count_repeated(reference, size, doubled, size, h, 0.5);
  CHECK(one.repeated == 1);
  CHECK(one.rate() == 0.5);
  CHECK(count_repeated({}, size, transformed, size, h, 1.5).rate() == 0.0);
}

TEST_CASE("Repeatability sweep: Harris repeats fully under a 90 degree rotation and well under 30 degrees") {
  cv::Mat image(96, 96, CV_64F, cv::Scalar(0.2));
  cv::rectangle(image, {20, 20}, {50, 45}, cv::Scalar(0.9), cv::FILLED);
  std::vector<cv::Point> triangle{{60, 70}, {85, 30}, {80, 80}};
  cv::fillConvexPoly(image, triangle, cv::Scalar(0.6));
  cv::GaussianBlur(image, image, {0, 0}, 1.0);
  HarrisOptions p;
  p.subpixel = true;
  std::vector<RepeatabilityDetector> detectors{{"harris, subpix", [&](const cv::Mat& g) { return harris_corners(g, p); }}};
  const auto rows = repeatability_sweep("synthetic", image, "rotation", {0.0, 30.0, 90.0}, detectors, {0.5, 1.5});
  REQUIRE(rows.size() == 6);
  CHECK(rows[0].parameter == 0.0);
  CHECK(rows[0].count.rate() == 1.0);
  CHECK(rows[0].count.reference >= 6);
  // The image is 96 x 96 with centre 47.5: a quarter turn maps the pixel grid onto itself.
  CHECK(rows[4].parameter == 90.0);
  CHECK(rows[4].count.rate() == Approx(1.0));
  CHECK(rows[3].epsilon == 1.5);
  CHECK(rows[3].count.rate() >= 0.8);
  CHECK_THROWS_WITH(repeatability_sweep("x", image, "shear", {1.0}, detectors, {1.0}), Catch::Contains("unknown transformation"));
}
