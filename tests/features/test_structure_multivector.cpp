#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "feature_option_checks.hpp"
#include "point_feature_test_images.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/features/features_nodes.hpp"
#include "visatec/features/structure_multivector.hpp"

using namespace visatec;
using namespace visatec::features;

namespace {
constexpr double kPi = std::numbers::pi;

// Difference-of-Poisson band-pass at radial frequency rho (cycles/pixel).
double band(double rho, double fine, double coarse) {
  return std::exp(-2 * kPi * fine * rho) - std::exp(-2 * kPi * coarse * rho);
}

// Two perpendicular plane waves: a major one along theta (amplitude 1, phase
// offset phi_major) and a minor one along theta + pi/2 (amplitude a, phi_minor).
cv::Mat two_waves(double theta, double rho, double phi_major, double a, double phi_minor) {
  cv::Mat image(128, 128, CV_64F);
  const double w = 2 * kPi * rho;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x)
      image.at<double>(y, x) = std::cos(w * (x * std::cos(theta) + y * std::sin(theta)) + phi_major) +
                               a * std::cos(w * (-x * std::sin(theta) + y * std::cos(theta)) + phi_minor);
  return image;
}
}  // namespace

TEST_CASE("Structure multivector of a plane wave: orientation, amplitude and phase in closed form") {
  const double theta = 0.5, rho = 0.11, phi = 0.3;
  StructureMultivectorOptions p;
  const auto fields = structure_multivector(two_waves(theta, rho, phi, 0.0, 0.0), p);
  const double amplitude = band(rho, p.fine_scale, p.coarse_scale);
  for (const auto& [x, y] : {std::pair{64, 64}, std::pair{50, 75}, std::pair{80, 40}}) {
    INFO("at " << x << ", " << y);
    CHECK(fields.orientation.at<double>(y, x) == Approx(theta).margin(2e-3));
    CHECK(fields.major_amplitude.at<double>(y, x) == Approx(amplitude).epsilon(5e-3));
    CHECK(fields.minor_amplitude.at<double>(y, x) < 2e-3 * amplitude);
    // Local phase = the wave's argument (mod 2 pi).
    const double expected = 2 * kPi * rho * (x * std::cos(theta) + y * std::sin(theta)) + phi;
    CHECK(std::remainder(fields.major_phase.at<double>(y, x) - expected, 2 * kPi) == Approx(0.0).margin(5e-3));
  }
}

TEST_CASE("Structure multivector splits two perpendicular signals into major and minor parts") {
  const double theta = 2.0, rho = 0.09, phi_major = 1.1, a = 0.4, phi_minor = -0.7;
  StructureMultivectorOptions p;
  const auto fields = structure_multivector(two_waves(theta, rho, phi_major, a, phi_minor), p);
  const double gain = band(rho, p.fine_scale, p.coarse_scale);
  for (const auto& [x, y] : {std::pair{64, 64}, std::pair{55, 70}}) {
    INFO("at " << x << ", " << y);
    CHECK(fields.orientation.at<double>(y, x) == Approx(theta).margin(2e-3));
    CHECK(fields.major_amplitude.at<double>(y, x) == Approx(gain).epsilon(5e-3));
    CHECK(fields.minor_amplitude.at<double>(y, x) == Approx(a * gain).epsilon(1e-2));
    // The minor wave runs along theta + pi/2 = (-sin, cos).
    const double minor_argument =
        2 * kPi * rho * (-x * std::sin(theta) + y * std::cos(theta)) + phi_minor;
    // Its sign convention depends on which of the two normals steers it: accept +-.
    const double phase = fields.minor_phase.at<double>(y, x);
    const double error = std::min(std::abs(std::remainder(phase - minor_argument, 2 * kPi)),
                                  std::abs(std::remainder(phase + minor_argument, 2 * kPi)));
    CHECK(error < 1e-2);
  }
  // Rotating the pattern by 90 degrees keeps the amplitudes (rotation invariance).
  const auto turned = structure_multivector(two_waves(theta + kPi / 2, rho, phi_minor, 1.0 / a, phi_major), p);
  CHECK(turned.major_amplitude.at<double>(64, 64) == Approx(gain / a).epsilon(1e-2));
  CHECK(turned.minor_amplitude.at<double>(64, 64) == Approx(gain).epsilon(1e-2));
}

TEST_CASE("Structure multivector finds the corners of a rendered square, stable under sub-pixel shifts") {
  StructureMultivectorOptions p;
  p.max_keypoints = 4;
  struct Square {
    double x0, y0, x1, y1;
  };
  auto corners_of = [&](const Square& s) {
    auto k = structure_multivector_corners(test_images::rendered_rectangle({72, 68}, s.x0, s.y0, s.x1, s.y1), p);
    std::sort(k.begin(), k.end(), [](const Keypoint& a, const Keypoint& b) {
      return std::pair(a.position.y > 34, a.position.x > 35) < std::pair(b.position.y > 34, b.position.x > 35);
    });
    return k;
  };
  const Square base{20, 19, 50, 49};
  const auto reference = corners_of(base);
  REQUIRE(reference.size() == 4);
  const cv::Point2d truth[] = {{base.x0, base.y0}, {base.x1, base.y0}, {base.x0, base.y1}, {base.x1, base.y1}};
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d d = reference[i].position - truth[i];
    INFO("corner " << i << " offset " << d);
    // On the bisector, inside the square, about 2.4 px in (the smoothed
    // minor energy's lobe; see StructureMultivectorOptions::energy_sigma).
    CHECK(std::abs(std::abs(d.x) - std::abs(d.y)) < 0.1);
    CHECK(cv::norm(d) == Approx(2.4).margin(0.3));
    CHECK(d.x * (truth[i].x - 35) < 0);
    CHECK(reference[i].attribute("minor_amplitude") > 0.05);
    CHECK(reference[i].response == Approx(reference[0].response).epsilon(1e-6));  // symmetric square
  }
  for (const auto& [dx, dy] : {std::pair{0.4, -0.3}, std::pair{0.25, 0.7}}) {
    const auto shifted = corners_of({base.x0 + dx, base.y0 + dy, base.x1 + dx, base.y1 + dy});
    REQUIRE(shifted.size() == 4);
    for (int i = 0; i < 4; ++i) {
      INFO("corner " << i << " shift " << dx << ", " << dy);
      CHECK(shifted[i].position.x - reference[i].position.x == Approx(dx).margin(0.4));
      CHECK(shifted[i].position.y - reference[i].position.y == Approx(dy).margin(0.4));
    }
  }
  // No corners on a straight edge or a flat image.
  CHECK(structure_multivector_corners(test_images::rendered_rectangle({60, 60}, 30.3, -10, 100, 100), p).empty());
  CHECK(structure_multivector_corners(cv::Mat(40, 40, CV_64F, cv::Scalar(0.5)), p).empty());
}

TEST_CASE("features.StructureMultivector node outputs corners and the five fields, rejects bad input") {
  Registry registry;
  register_features_nodes(registry);
  testing::NodeHarness node(registry, "features.StructureMultivector", {{"max_keypoints", std::int64_t(4)}});
  cv::Mat image8;
  test_images::rendered_rectangle({64, 60}, 15, 14, 45, 44).convertTo(image8, CV_8U, 255.0);
  node.set_input("image", image8);
  node.process();
  const auto& keypoints = node.output<Keypoints>("keypoints");
  CHECK(keypoints.size() == 4);
  for (const char* field : {"orientation", "major_amplitude", "major_phase", "minor_amplitude", "minor_phase"}) {
    const auto& m = node.output<cv::Mat>(field);
    CHECK(m.size() == image8.size());
    CHECK(m.type() == CV_64FC1);
  }
  double lo, hi;
  cv::minMaxLoc(node.output<cv::Mat>("orientation"), &lo, &hi);
  CHECK(lo >= 0.0);
  CHECK(hi < kPi);
  CHECK(keypoints[0].attribute("orientation", -1) >= 0.0);

  node.set_input("image", cv::Mat());
  CHECK_THROWS_WITH(node.process(), Catch::Contains("features.StructureMultivector") && Catch::Contains("empty"));
  node.set_input("image", cv::Mat(10, 10, CV_32S, cv::Scalar(0)));
  CHECK_THROWS_WITH(node.process(), Catch::Contains("unsupported image depth 32S"));
  const auto problems =
      test_checks::parameter_problems("features.StructureMultivector", {"fine_scale: 3.0", "coarse_scale: 2.0"});
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].where.line == test_checks::kFirstParamLine + 1);
  CHECK_THAT(problems[0].message, Catch::Contains("'coarse_scale': must exceed fine_scale"));
}
