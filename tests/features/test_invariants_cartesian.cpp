#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "feature_option_checks.hpp"
#include "point_feature_test_images.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/features/cartesian_invariants.hpp"
#include "visatec/features/features_nodes.hpp"

using namespace visatec;
using namespace visatec::features;

namespace {
constexpr double kPi = std::numbers::pi;

// A cubic polynomial image about (ox, oy); Gaussian smoothing maps it to a
// polynomial with known coefficients (E[(x + X)^n], X ~ N(0, sigma^2)).
struct Cubic {
  double c00 = 0.3, c10 = 0.02, c01 = -0.015, c20 = 0.001, c11 = -0.0015, c02 = 0.0008;
  double c30 = 2e-5, c21 = -3e-5, c12 = 1e-5, c03 = 4e-5;
  double ox = 40, oy = 41;
  double operator()(double x, double y) const {
    x -= ox, y -= oy;
    return c00 + c10 * x + c01 * y + c20 * x * x + c11 * x * y + c02 * y * y + c30 * x * x * x + c21 * x * x * y +
           c12 * x * y * y + c03 * y * y * y;
  }
  // The sigma-normalised jet of the smoothed image at (x, y).
  GaussianJet jet(double x, double y, double s) const {
    x -= ox, y -= oy;
    const double s2 = s * s;
    GaussianJet j;
    j.l = (*this)(x + ox, y + oy) + s2 * (c20 + c02) + s2 * (3 * c30 * x + c21 * y + c12 * x + 3 * c03 * y);
    j.lx = c10 + 2 * c20 * x + c11 * y + 3 * c30 * x * x + 2 * c21 * x * y + c12 * y * y + s2 * (3 * c30 + c12);
    j.ly = c01 + c11 * x + 2 * c02 * y + c21 * x * x + 2 * c12 * x * y + 3 * c03 * y * y + s2 * (c21 + 3 * c03);
    j.lxx = 2 * c20 + 6 * c30 * x + 2 * c21 * y;
    j.lxy = c11 + 2 * c21 * x + 2 * c12 * y;
    j.lyy = 2 * c02 + 2 * c12 * x + 6 * c03 * y;
    j.lxxx = 6 * c30, j.lxxy = 2 * c21, j.lxyy = 2 * c12, j.lyyy = 6 * c03;
    j.lx *= s, j.ly *= s;
    j.lxx *= s2, j.lxy *= s2, j.lyy *= s2;
    j.lxxx *= s2 * s, j.lxxy *= s2 * s, j.lxyy *= s2 * s, j.lyyy *= s2 * s;
    return j;
  }
  cv::Mat image(cv::Size size) const {
    cv::Mat m(size, CV_64F);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) m.at<double>(y, x) = (*this)(x, y);
    return m;
  }
};

// The invariants in gauge coordinates, computed independently of the tensor
// contractions: w = grad L / |grad L|, v = (-Ly, Lx) / |grad L|.
CartesianInvariants gauge_invariants(const GaussianJet& j) {
  const double g = std::hypot(j.lx, j.ly);
  const double w[2] = {j.lx / g, j.ly / g}, v[2] = {-j.ly / g, j.lx / g};
  auto d2 = [&](const double* a, const double* b) {
    return j.lxx * a[0] * b[0] + j.lxy * (a[0] * b[1] + a[1] * b[0]) + j.lyy * a[1] * b[1];
  };
  auto d3 = [&](const double* a, const double* b, const double* c) {
    const double t[2][2][2] = {{{j.lxxx, j.lxxy}, {j.lxxy, j.lxyy}}, {{j.lxxy, j.lxyy}, {j.lxyy, j.lyyy}}};
    double sum = 0;
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q < 2; ++q)
        for (int r = 0; r < 2; ++r) sum += t[p][q][r] * a[p] * b[q] * c[r];
    return sum;
  };
  const double g2 = g * g, g3 = g2 * g;
  return {j.l,          g2,           d2(v, v) * g2,   -d2(v, w) * g2,  d2(w, w) * g2,
          d3(v, v, v) * g3, d3(v, v, w) * g3, -d3(v, w, w) * g3, d3(w, w, w) * g3};
}

void check_jet(const GaussianJet& a, const GaussianJet& b, double tolerance) {
  const double got[] = {a.l, a.lx, a.ly, a.lxx, a.lxy, a.lyy, a.lxxx, a.lxxy, a.lxyy, a.lyyy};
  const double want[] = {b.l, b.lx, b.ly, b.lxx, b.lxy, b.lyy, b.lxxx, b.lxxy, b.lxyy, b.lyyy};
  for (int i = 0; i < 10; ++i) {
    INFO("jet component " << i);
    CHECK(got[i] == Approx(want[i]).margin(tolerance));
  }
}
}  // namespace

TEST_CASE("Gaussian jet of a cubic polynomial image matches the closed form") {
  const Cubic cubic;
  const cv::Mat image = cubic.image({81, 81});
  for (double sigma : {1.0, 2.0, 3.0})
    for (const cv::Point2d p : {cv::Point2d(40, 41), cv::Point2d(38.3, 42.6), cv::Point2d(43.5, 39.25)}) {
      INFO("sigma " << sigma << " at " << p);
      check_jet(gaussian_jet(image, p, sigma), cubic.jet(p.x, p.y, sigma), 1e-6);
    }
}

TEST_CASE("Cartesian invariants of a cubic image equal their gauge-coordinate closed forms") {
  const Cubic cubic;
  for (const cv::Point2d p : {cv::Point2d(40, 41), cv::Point2d(30.5, 47.25), cv::Point2d(52, 33)}) {
    const GaussianJet jet = cubic.jet(p.x, p.y, 2.0);
    const auto ir = cartesian_invariants(jet);
    const auto gauge = gauge_invariants(jet);
    for (int i = 0; i < 9; ++i) {
      INFO("IR" << i + 1);
      CHECK(ir[i] == Approx(gauge[i]).epsilon(1e-9).margin(1e-15));
    }
  }
  // And a hand-computed case: L = x on a unit gradient has only IR1, IR2.
  GaussianJet ramp;
  ramp.l = 0.5, ramp.lx = 1.0;
  const auto ir = cartesian_invariants(ramp);
  CHECK(ir[0] == 0.5);
  CHECK(ir[1] == 1.0);
  for (int i = 2; i < 9; ++i) CHECK(ir[i] == 0.0);
}

TEST_CASE("Cartesian invariants of a Gaussian blob follow the smoothed blob's closed form") {
  // I = exp(-r^2 / 2 s^2) smoothed at sigma: a s^2/(s^2+sigma^2) exp(-r^2 / 2(s^2+sigma^2)).
  const double s = 4.0, sigma = 2.0, t = s * s + sigma * sigma;
  const cv::Mat image = test_images::blob_image({81, 81}, {{40, 40, s, 1.0}}, 0.0);
  const cv::Point2d p(43.0, 38.5);
  const double dx = p.x - 40, dy = p.y - 40, r2 = dx * dx + dy * dy;
  const double l = s * s / t * std::exp(-r2 / (2 * t));
  const auto ir = cartesian_invariants(gaussian_jet(image, p, sigma));
  CHECK(ir[0] == Approx(l).epsilon(1e-5));
  // |grad L|^2 = L^2 r^2 / t^2, sigma-normalised by sigma^2.
  CHECK(ir[1] == Approx(l * l * r2 / (t * t) * sigma * sigma).epsilon(1e-5));
  // Radial symmetry: the mixed (odd) invariants vanish.
  CHECK(ir[3] == Approx(0.0).margin(1e-7));
  CHECK(ir[7] == Approx(0.0).margin(1e-7));
}

TEST_CASE("Cartesian invariants are unchanged by a 90 degree rotation and within 5% under 30 degrees") {
  const int size = 81;
  const cv::Mat image = test_images::asymmetric_blobs(size);
  const cv::Point2d centre(40, 40);
  const std::vector<double> sigmas{1.5, 3.0};
  // Points with structure (on blob flanks), and their images under rotation about the centre.
  const std::vector<cv::Point2d> points{{43, 36}, {37, 45}, {40, 40}, {47.5, 41.5}};
  Keypoints keypoints;
  for (const auto& p : points) keypoints.push_back(Keypoint{p, 0.0, {}});
  const cv::Mat reference = cartesian_invariant_descriptors(image, keypoints, sigmas);
  REQUIRE(reference.size() == cv::Size(18, 4));

  cv::Mat turned;
  cv::rotate(image, turned, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (size - 1 - y, x)
  Keypoints turned_points;
  for (const auto& p : points) turned_points.push_back(Keypoint{{size - 1 - p.y, p.x}, 0.0, {}});
  const cv::Mat quarter = cartesian_invariant_descriptors(turned, turned_points, sigmas);
  for (int n = 0; n < 4; ++n)
    for (int i = 0; i < 18; ++i) {
      INFO("point " << n << " invariant " << i);
      CHECK(quarter.at<double>(n, i) == Approx(reference.at<double>(n, i)).epsilon(1e-9).margin(1e-14));
    }

  const double angle = kPi / 6;
  const cv::Mat thirty_image = test_images::rotated(image, centre, angle);
  Keypoints thirty_points;
  for (const auto& p : points) {
    const cv::Point2d d = p - centre;
    thirty_points.push_back(Keypoint{
        centre + cv::Point2d(d.x * std::cos(angle) - d.y * std::sin(angle), d.x * std::sin(angle) + d.y * std::cos(angle)),
        0.0, {}});
  }
  const cv::Mat thirty = cartesian_invariant_descriptors(thirty_image, thirty_points, sigmas);
  for (int n = 0; n < 4; ++n)
    for (int i = 0; i < 18; ++i) {
      // 5% of the invariant, or of half the largest invariant of the same order at
      // that point and scale for one that is nearly zero there.
      const int order_start[] = {0, 1, 2, 2, 2, 5, 5, 5, 5};
      const int order_end[] = {1, 2, 5, 5, 5, 9, 9, 9, 9};
      const int scale = i / 9, k = i % 9;
      double group = 0;
      for (int m = order_start[k]; m < order_end[k]; ++m) group = std::max(group, std::abs(reference.at<double>(n, 9 * scale + m)));
      INFO("point " << n << " invariant " << i);
      CHECK(std::abs(thirty.at<double>(n, i) - reference.at<double>(n, i)) <=
            0.05 * std::max(std::abs(reference.at<double>(n, i)), 0.5 * group));
    }
}

TEST_CASE("features.CartesianInvariants node adds ir attributes per scale and rejects bad input") {
  Registry registry;
  register_features_nodes(registry);
  testing::NodeHarness node(registry, "features.CartesianInvariants", {{"sigmas", std::vector<double>{1.5, 3.0}}});
  cv::Mat image8;
  test_images::asymmetric_blobs(61).convertTo(image8, CV_8U, 255.0);
  node.set_input("image", image8);
  node.set_input("keypoints", Keypoints{Keypoint{{30, 30}, 1.0, {{"scale", 2.0}}}, Keypoint{{20.5, 33.5}, 0.5, {}}});
  node.process();
  const auto& keypoints = node.output<Keypoints>("keypoints");
  const auto& descriptors = node.output<cv::Mat>("descriptors");
  REQUIRE(keypoints.size() == 2);
  CHECK(descriptors.size() == cv::Size(18, 2));
  CHECK(keypoints[0].attribute("scale") == 2.0);  // input attributes kept
  CHECK(keypoints[0].attribute("ir1_s0", -1) == descriptors.at<double>(0, 0));
  CHECK(keypoints[1].attribute("ir9_s1", -1) == descriptors.at<double>(1, 17));
  CHECK(keypoints[0].attribute("ir1_s0") == Approx(image8.at<unsigned char>(30, 30) / 255.0).epsilon(0.1));

  node.set_input("image", cv::Mat());
  CHECK_THROWS_WITH(node.process(), Catch::Contains("features.CartesianInvariants") && Catch::Contains("empty"));
  node.set_input("image", cv::Mat(10, 10, CV_8S, cv::Scalar(0)));
  CHECK_THROWS_WITH(node.process(), Catch::Contains("unsupported image depth 8S"));
  const auto problems = test_checks::parameter_problems("features.CartesianInvariants", {"sigmas: []"});
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].where.line == test_checks::kFirstParamLine);
  CHECK_THAT(problems[0].message, Catch::Contains("'sigmas': must list at least one scale"));
  CHECK_THROWS_AS(testing::NodeHarness(registry, "features.CartesianInvariants", {{"sigmas", std::vector<double>{0.1}}}),
                  ParamError);
  CHECK_THROWS_AS(cartesian_invariant_descriptors(image8, {}, {0.0}), std::invalid_argument);
}
