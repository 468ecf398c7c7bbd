// The virtual camera renders world points where the pin-hole model puts them.
#include <catch2/catch.hpp>

#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "sim_test_support.hpp"
#include "visatec/sim/render.hpp"
#include "visatec/sim/scene_coordinates.hpp"

using namespace visatec;
using visatec::sim::testing::look_at;
using visatec::sim::testing::scene_path;

namespace {

CameraModel off_centre_camera() {
  CameraModel camera;
  camera.width = 160;
  camera.height = 120;
  camera.camera_matrix = cv::Matx33d(170.0, 0, 71.3, 0, 160.0, 66.8, 0, 0, 1);
  return camera;
}

// Intensity-weighted centroid of the whole image (black background).
cv::Point2d centroid(const cv::Mat& image) {
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(gray, false);
  REQUIRE(m.m00 > 0);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

}  // namespace

TEST_CASE("pov_camera of a centred camera looks straight down the optical axis", "[sim][projection]") {
  const auto camera = CameraModel::from_fov(160, 120, 60.0 * M_PI / 180.0);
  const auto pov = sim::pov_camera(camera, Pose::identity());
  // World camera axes (x right, y down, z forward) in scene coordinates (x, z, y).
  CHECK(pov.direction.x() == Approx(0).margin(1e-12));
  CHECK(pov.direction.y() == Approx(1));
  CHECK(pov.direction.z() == Approx(0).margin(1e-12));
  CHECK(pov.right.x() == Approx(160.0 / camera.fx()));
  CHECK(pov.up.z() == Approx(-120.0 / camera.fy()));
  // 60 degrees across the image: |right| / 2 / |direction| = tan(30 deg).
  CHECK(pov.right.norm() / 2 == Approx(std::tan(30.0 * M_PI / 180.0)));
}

TEST_CASE("a sphere renders within 0.2 px of its pin-hole projection over 20 random poses", "[sim][projection]") {
  const Eigen::Vector3d marker(0.05, -0.03, 0.02);
  const auto camera = off_centre_camera();
  std::mt19937 random(20260314);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Pose> poses;
  std::vector<cv::Point2d> expected;
  while (poses.size() < 20) {
    const double distance = 0.3 + 0.1 * unit(random);
    Eigen::Vector3d direction(unit(random), unit(random), 1.0 + 0.5 * unit(random));
    const Eigen::Vector3d eye = marker + distance * direction.normalized();
    const Eigen::Vector3d aim = marker + 0.06 * Eigen::Vector3d(unit(random), unit(random), unit(random));
    const Pose wMc = look_at(eye, aim, M_PI * unit(random));
    const Eigen::Vector3d in_camera = wMc.inverse().transform(marker);
    const cv::Point2d pixel = camera.project(in_camera);
    if (pixel.x < 12 || pixel.x > camera.width - 13 || pixel.y < 12 || pixel.y > camera.height - 13) continue;
    poses.push_back(wMc);
    expected.push_back(pixel);
  }
  sim::RenderOptions options;
  options.declarations = {{"MarkerX", marker.x()}, {"MarkerY", marker.y()}, {"MarkerZ", marker.z()},
                          {"MarkerRadius", 0.004}};
  options.antialias_depth = 6;         // 36 samples on the rim pixels
  options.antialias_threshold = 0.01;  // only where the sphere's edge is
  const auto images = sim::render_batch(scene_path("marker_sphere.pov"), camera, poses, options);
  REQUIRE(images.size() == poses.size());
  double worst = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const cv::Point2d found = centroid(images[i]);
    const double error = cv::norm(found - expected[i]);
    INFO("view " << i << ": expected " << expected[i] << ", rendered " << found);
    CHECK(error < 0.2);
    worst = std::max(worst, error);
  }
  WARN("worst projection error over 20 views: " << worst << " px");
}

TEST_CASE("a distorted camera renders a point at its distorted projection, with no black rim", "[sim][projection]") {
  CameraModel camera = CameraModel::from_fov(160, 120, 70.0 * M_PI / 180.0);
  camera.distortion = {-0.3, 0.1, 0.002, -0.001, 0.0};
  const CameraModel ideal = sim::ideal_camera_for(camera);
  CHECK(ideal.width > camera.width);  // barrel distortion sees more than the ideal view
  CHECK(ideal.fx() == camera.fx());
  CHECK(ideal.distortion.empty());

  const Eigen::Vector3d marker(0.0, 0.0, 0.0);
  // The marker towards the image corner, where the distortion is strong.
  const Pose wMc = look_at({0.0, 0.0, 0.3}, {0.15, 0.08, 0.0}, 0.0);
  sim::RenderOptions options;
  options.declarations = {{"MarkerRadius", 0.004}};
  options.antialias_depth = 5;
  options.antialias_threshold = 0.01;
  const cv::Mat image = sim::render(scene_path("marker_sphere.pov"), camera, wMc, options);
  REQUIRE(image.size() == cv::Size(160, 120));
  const Eigen::Vector3d p = wMc.inverse().transform(marker);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(std::vector<cv::Point3d>{{p.x(), p.y(), p.z()}}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    cv::Mat(camera.camera_matrix), camera.distortion, expected);
  const cv::Point2d ideal_pixel = camera.project(p);
  INFO("ideal " << ideal_pixel << ", distorted " << expected[0]);
  CHECK(cv::norm(ideal_pixel - expected[0]) > 3);  // the test would notice a missing distortion
  const double error = cv::norm(centroid(image) - expected[0]);
  CHECK(error < 0.3);
  WARN("distorted projection error: " << error << " px (distortion shift " << cv::norm(ideal_pixel - expected[0])
                                      << " px)");

  // The plate scene's grey floor fills every pixel: no black rim from the warp.
  options = {};
  options.antialias_depth = 0;
  const cv::Mat plate = sim::render(scene_path("calibration_plate.pov"), camera, look_at({0, 0, 0.4}, {0, 0, 0}), options);
  cv::Mat gray;
  cv::cvtColor(plate, gray, cv::COLOR_BGR2GRAY);
  double darkest = 0;
  cv::minMaxLoc(gray, &darkest);
  CHECK(darkest > 3);
}
