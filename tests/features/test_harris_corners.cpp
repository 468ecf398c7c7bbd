#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>
#include <utility>

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "feature_option_checks.hpp"
#include "point_feature_test_images.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/features/features_nodes.hpp"
#include "visatec/features/harris.hpp"
#include "visatec/features/response_peaks.hpp"

using namespace visatec;
using namespace visatec::features;

namespace {
// Shapes of different contrast and apex angle, lightly blurred, 8-bit.
cv::Mat corner_scene() {
  cv::Mat image(120, 160, CV_8U, cv::Scalar(30));
  cv::rectangle(image, {20, 20}, {60, 55}, cv::Scalar(220), cv::FILLED);
  cv::rectangle(image, {90, 15}, {140, 45}, cv::Scalar(120), cv::FILLED);
  std::vector<cv::Point> triangle{{30, 100}, {75, 70}, {70, 110}};
  cv::fillConvexPoly(image, triangle, cv::Scalar(180));
  std::vector<cv::Point> wedge{{100, 100}, {150, 60}, {145, 110}};
  cv::fillConvexPoly(image, wedge, cv::Scalar(90));
  cv::GaussianBlur(image, image, {0, 0}, 0.8);
  return image;
}

// Spearman rank correlation of two equally long samples.
double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<int> order(v.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int i, int j) { return v[i] < v[j]; });
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < order.size(); ++i) r[order[i]] = double(i);
    return r;
  };
  const auto ra = ranks(a), rb = ranks(b);
  const double n = double(a.size());
  double d2 = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) d2 += (ra[i] - rb[i]) * (ra[i] - rb[i]);
  return 1.0 - 6.0 * d2 / (n * (n * n - 1.0));
}
}  // namespace

TEST_CASE("Harris response equals cv::cornerHarris's for the same gradients and box window") {
  const cv::Mat image = corner_scene();
  cv::Mat opencv;
  cv::cornerHarris(image, opencv, 3, 3, 0.04, cv::BORDER_REFLECT_101);
  // cornerHarris's gradients: 3x3 Sobel scaled by 1 / (2^(ksize-1) * blockSize * 255).
  const double scale = 1.0 / (4.0 * 3.0 * 255.0);
  cv::Mat ix, iy;
  cv::Sobel(image, ix, CV_64F, 1, 0, 3, scale, 0, cv::BORDER_REFLECT_101);
  cv::Sobel(image, iy, CV_64F, 0, 1, 3, scale, 0, cv::BORDER_REFLECT_101);
  HarrisOptions p;
  p.window = HarrisWindow::Box;
  p.window_size = 3;
  p.k = 0.04;
  const cv::Mat mine = harris_response_from_gradients(ix, iy, p);
  cv::Mat opencv64;
  opencv.convertTo(opencv64, CV_64F);
  double max_abs = 0;
  cv::minMaxLoc(cv::abs(opencv64), nullptr, &max_abs);
  CHECK(max_abs > 0);
  // cornerHarris works in float: agreement to float precision.
  CHECK(cv::norm(mine, opencv64, cv::NORM_INF) < 1e-4 * max_abs);
}

TEST_CASE("Harris detector ranks corners as cv::cornerHarris does with the same window") {
  const cv::Mat image = corner_scene();
  cv::Mat opencv;
  cv::cornerHarris(image, opencv, 3, 3, 0.04, cv::BORDER_REFLECT_101);
  cv::Mat opencv64;
  opencv.convertTo(opencv64, CV_64F);
  double opencv_max = 0;
  cv::minMaxLoc(opencv64, nullptr, &opencv_max);
  const auto reference = find_response_peaks(opencv64, 0.01 * opencv_max, 3, 3, 0);
  REQUIRE(reference.size() >= 10);

  // Gaussian derivatives at sigma 0.8 approximate the 3x3 Sobel; same 3x3 box window.
  HarrisOptions p;
  p.derivative_sigma = 0.8;
  p.window = HarrisWindow::Box;
  p.window_size = 3;
  p.threshold = 0.01;
  p.nms_radius = 3;
  const Keypoints mine = harris_corners(image, p);
  REQUIRE(mine.size() >= 10);
  const cv::Mat my_response = harris_response(image, p);

  // The same corners: every strong OpenCV peak has one of ours within one
  // pixel diagonally (Gaussian derivatives put an L-corner's maximum one pixel
  // further inside than the 3x3 Sobel does).
  const std::size_t strong = std::min<std::size_t>(12, reference.size());
  int found = 0;
  for (std::size_t i = 0; i < strong; ++i) {
    for (const auto& k : mine)
      if (cv::norm(k.position - cv::Point2d(reference[i].pixel)) <= 1.5) {
        ++found;
        break;
      }
  }
  CHECK(found == int(strong));
  // The same order: rank correlation of both responses at OpenCV's peaks.
  std::vector<double> a, b;
  for (const auto& peak : reference) {
    a.push_back(peak.value);
    b.push_back(my_response.at<double>(peak.pixel));
  }
  CHECK(spearman(a, b) > 0.95);
}

TEST_CASE("Harris sub-pixel mode follows a sub-pixel shift of a rendered square") {
  HarrisOptions p;
  p.max_keypoints = 4;
  p.subpixel = true;
  auto sorted_corners = [&](double dx, double dy, bool subpixel) {
    p.subpixel = subpixel;
    auto k = harris_corners(test_images::rendered_rectangle({64, 64}, 16 + dx, 17 + dy, 46 + dx, 45 + dy), p);
    std::sort(k.begin(), k.end(), [](const Keypoint& a, const Keypoint& b) {
      // By quadrant of the 64 x 64 image: top-left, top-right, bottom-left, bottom-right.
      return std::pair(a.position.y > 32, a.position.x > 32) < std::pair(b.position.y > 32, b.position.x > 32);
    });
    return k;
  };
  const auto reference = sorted_corners(0, 0, true);
  REQUIRE(reference.size() == 4);
  for (const auto& [dx, dy] : {std::pair{0.3, 0.45}, std::pair{-0.25, 0.1}, std::pair{0.5, -0.5}}) {
    const auto shifted = sorted_corners(dx, dy, true);
    REQUIRE(shifted.size() == 4);
    for (int i = 0; i < 4; ++i) {
      CHECK(shifted[i].position.x - reference[i].position.x == Approx(dx).margin(0.06));
      CHECK(shifted[i].position.y - reference[i].position.y == Approx(dy).margin(0.06));
    }
    // Without the fit the error is the pixel rounding.
    const auto pixel = sorted_corners(dx, dy, false);
    REQUIRE(pixel.size() == 4);
    for (int i = 0; i < 4; ++i) {
      CHECK(std::abs(pixel[i].position.x - reference[i].position.x - dx) <= 0.6);
      CHECK(std::abs(pixel[i].position.y - reference[i].position.y - dy) <= 0.6);
    }
  }
}

TEST_CASE("Harris finds the corners of a rendered square on their bisectors") {
  // Square [20.4, 50.4] x [18.7, 48.7]: corners at sub-pixel positions.
  const double x0 = 20.4, y0 = 18.7, x1 = 50.4, y1 = 48.7;
  const cv::Mat image = test_images::rendered_rectangle({72, 68}, x0, y0, x1, y1);
  HarrisOptions p;
  p.subpixel = true;
  p.max_keypoints = 4;
  const auto corners = harris_corners(image, p);
  REQUIRE(corners.size() == 4);
  const cv::Point2d truth[] = {{x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}};
  std::vector<double> offsets;
  for (const auto& t : truth) {
    const auto nearest = std::min_element(corners.begin(), corners.end(), [&](const Keypoint& a, const Keypoint& b) {
      return cv::norm(a.position - t) < cv::norm(b.position - t);
    });
    const cv::Point2d d = nearest->position - t;
    // A right-angle corner's maximum lies on the bisector, displaced inwards by
    // about the integration scale (a known Harris localisation bias).
    CHECK(std::abs(std::abs(d.x) - std::abs(d.y)) < 0.1);
    CHECK(cv::norm(d) < 2.0);
    CHECK(d.x * (t.x == x0 ? 1 : -1) > 0);  // inside the square
    offsets.push_back(cv::norm(d));
  }
  // All four corners are displaced alike (translation equivariance at sub-pixel positions).
  const auto [lo, hi] = std::minmax_element(offsets.begin(), offsets.end());
  CHECK(*hi - *lo < 0.1);
}

TEST_CASE("Harris keeps peaks above the relative threshold, apart by the NMS radius, strongest first") {
  const cv::Mat image = corner_scene();
  HarrisOptions p;
  p.threshold = 0.05;
  p.nms_radius = 5;
  const auto corners = harris_corners(image, p);
  REQUIRE(corners.size() >= 8);
  const cv::Mat response = harris_response(image, p);
  double max_response = 0;
  cv::minMaxLoc(response, nullptr, &max_response);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    CHECK(corners[i].response >= p.threshold * max_response);
    if (i > 0) CHECK(corners[i].response <= corners[i - 1].response);
    for (std::size_t j = 0; j < i; ++j) {
      const cv::Point2d d = corners[i].position - corners[j].position;
      CHECK(std::max(std::abs(d.x), std::abs(d.y)) > p.nms_radius);
    }
  }
  p.max_keypoints = 3;
  CHECK(harris_corners(image, p).size() == 3);
  CHECK(harris_corners(cv::Mat(40, 40, CV_8U, cv::Scalar(77)), p).empty());  // flat: no corners
}

TEST_CASE("features.Harris node detects corners and rejects bad images clearly") {
  Registry registry;
  register_features_nodes(registry);
  testing::NodeHarness harris(registry, "features.Harris", {{"subpixel", true}, {"max_keypoints", std::int64_t(4)}});
  harris.set_input("image", test_images::rendered_rectangle({40, 40}, 10.2, 10.7, 30.2, 30.7));
  harris.process();
  const auto& keypoints = harris.output<Keypoints>("keypoints");
  REQUIRE(keypoints.size() == 4);
  for (const auto& k : keypoints) CHECK(k.position.x != std::round(k.position.x));  // sub-pixel
  CHECK(keypoints[0].attribute("derivative_sigma") == 1.0);

  harris.set_input("image", cv::Mat());
  CHECK_THROWS_WITH(harris.process(), Catch::Contains("features.Harris") && Catch::Contains("empty"));
  harris.set_input("image", cv::Mat(20, 20, CV_32S, cv::Scalar(1)));
  CHECK_THROWS_WITH(harris.process(), Catch::Contains("unsupported image depth 32S"));
  harris.set_input("image", cv::Mat(20, 20, CV_8UC2, cv::Scalar(1, 2)));
  CHECK_THROWS_WITH(harris.process(), Catch::Contains("channel count 2"));
  CHECK_THROWS_AS(testing::NodeHarness(registry, "features.Harris", {{"window", std::string("hann")}}), ParamError);

  // An even box is refused where validate reports it: at window_size's line.
  const auto problems = test_checks::parameter_problems("features.Harris", {"window: box", "window_size: 4"});
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].where.line == test_checks::kFirstParamLine + 1);
  CHECK_THAT(problems[0].message, Catch::Contains("'window_size': must be odd"));
  CHECK(test_checks::parameter_problems("features.Harris", {"window: gaussian", "window_size: 4"}).empty());
}
