// Sub-grid view interpolation (view_interpolation.hpp) on an analytic scene: a
// plane textured with Gaussian blobs, seen by the half-sphere's cameras (each
// pixel's ray meets the plane z = 0), so that every view, the twist between
// views and the foreshortening are exact.
#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/knowledge/view_grid.hpp"
#include "visatec/pose/view_interpolation.hpp"

using namespace visatec;
using namespace visatec::pose;

namespace {

constexpr double kDegree = M_PI / 180.0;

struct Blob {
  double x, y, sigma, grey;
};
// Not symmetric: a turn of the plane is never the same picture.
const Blob kBlobs[] = {{0.0, 0.0, 0.012, 200},    {0.035, 0.01, 0.008, 150}, {-0.02, 0.03, 0.01, 230},
                       {-0.03, -0.025, 0.009, 120}, {0.015, -0.035, 0.007, 180}};

cv::Mat render_plane(const CameraModel& camera, const Pose& cMo) {
  const Eigen::Isometry3d oMc = cMo.inverse().to_isometry();
  cv::Mat image(camera.height, camera.width, CV_8U);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector3d ray((x - camera.cx()) / camera.fx(), (y - camera.cy()) / camera.fy(), 1.0);
      const Eigen::Vector3d origin = oMc.translation(), direction = oMc.linear() * ray;
      const double t = -origin.z() / direction.z();
      const Eigen::Vector3d p = origin + t * direction;
      double value = 0;
      for (const Blob& b : kBlobs)
        value += b.grey * std::exp(-((p.x() - b.x) * (p.x() - b.x) + (p.y() - b.y) * (p.y() - b.y)) / (2 * b.sigma * b.sigma));
      image.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(value);
    }
  return image;
}

// The angle between two viewing directions (theta, phi) on the half-sphere.
double direction_angle(double theta1, double phi1, double theta2, double phi2) {
  const double c = std::cos(theta1) * std::cos(theta2) + std::sin(theta1) * std::sin(theta2) * std::cos(phi1 - phi2);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

Pose view_pose(double theta, double phi, double roll = 0) {
  return knowledge::half_sphere_view({theta, phi, roll, 0.4}).inverse();
}

const CameraModel kCamera = CameraModel::from_fov(120, 90, 40.0 * kDegree);

ViewPatchOptions small_patches() {
  ViewPatchOptions o;
  o.size = 40;
  o.step = 2.0;
  o.blur = 2.0;
  o.iterations = 20;
  return o;
}

// A 3 x 3 grid of views around (20, 40) deg, 10 deg apart, and their appearances.
std::vector<PatchView> grid_views(const ViewPatchOptions& o) {
  std::vector<PatchView> views;
  for (double theta : {10.0, 20.0, 30.0})
    for (double phi : {30.0, 40.0, 50.0}) {
      PatchView v;
      v.label = {theta * kDegree, phi * kDegree, 0.0, 0.4};
      v.cMo = view_pose(v.label.theta, v.label.phi);
      const cv::Mat image = render_plane(kCamera, v.cMo);
      v.patch = sample_patch(blurred_patch_source(image, o.blur), {kCamera.cx(), kCamera.cy()}, 0.0, 1.0, o);
      views.push_back(v);
    }
  return views;
}

}  // namespace

TEST_CASE("view twist: a camera rolled about its optical axis is turned by the roll") {
  const Pose a = view_pose(20 * kDegree, 40 * kDegree);
  const Eigen::Matrix3d roll = Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d turned = a.to_isometry();
  turned.linear() = roll * a.rotation_matrix();
  const Pose b = Pose::from_isometry(turned);
  CHECK(view_twist(a, b) == Approx(0.3).margin(1e-9));
  CHECK(view_twist(b, a) == Approx(-0.3).margin(1e-9));
  CHECK(view_twist(a, a) == Approx(0.0).margin(1e-12));
}

TEST_CASE("view appearances: derivatives from the grid neighbours, none for phi at the pole") {
  const ViewPatchOptions o = small_patches();
  std::vector<PatchView> views = grid_views(o);
  PatchView pole;
  pole.label = {0.0, 0.0, 0.0, 0.4};
  pole.cMo = view_pose(0, 0);
  pole.patch = views.front().patch.clone();
  views.push_back(pole);
  const std::vector<ViewAppearance> a = view_appearances(views, o);
  const ViewAppearance& centre = a[4];  // (20, 40)
  CHECK(!centre.d_theta.empty());
  CHECK(!centre.d2_theta.empty());
  CHECK(!centre.d_phi.empty());
  CHECK(!centre.d2_phi.empty());
  CHECK(!centre.d_theta_phi.empty());
  CHECK(centre.theta_step == Approx(10 * kDegree));
  const ViewAppearance& corner = a[0];  // (10, 30): one-sided, the pole below it is at another phi
  CHECK(!corner.d_phi.empty());
  CHECK(corner.d2_phi.empty());
  CHECK(a.back().d_phi.empty());  // the pole
  CHECK(cv::sum(centre.weight)[0] > 100);
}

TEST_CASE("view interpolation recovers a view between the training views and its in-plane turn") {
  const ViewPatchOptions o = small_patches();
  const std::vector<ViewAppearance> a = view_appearances(grid_views(o), o);
  const ViewAppearance& centre = a[4];  // (20, 40)
  const Pose centre_pose = view_pose(20 * kDegree, 40 * kDegree);
  for (const auto& [theta, phi] : {std::pair{23.0, 37.0}, std::pair{16.0, 44.0}, std::pair{20.0, 40.0}}) {
    const Pose truth = view_pose(theta * kDegree, phi * kDegree);
    const cv::Mat query = blurred_patch_source(render_plane(kCamera, truth), o.blur);
    // The query is the centre view turned by the twist of the centre against
    // it; a start 2 px and 2 deg off, 3 % too large.
    const double turn = view_twist(truth, centre_pose);
    const ViewInterpolation r =
        interpolate_view(query, centre, {kCamera.cx() + 2, kCamera.cy() - 1.5, turn + 2 * kDegree, 1.03}, o);
    INFO("theta " << theta << " phi " << phi << ": d_theta " << r.d_theta / kDegree << ", d_phi " << r.d_phi / kDegree
                  << ", correlation " << r.correlation);
    REQUIRE(r.accepted);
    CHECK(r.d_theta / kDegree == Approx(theta - 20).margin(0.3));
    // phi shows in the foreshortening alone (sin theta of a theta change):
    // its error is checked as the viewing direction's.
    const double direction = direction_angle(theta * kDegree, phi * kDegree, (20 * kDegree + r.d_theta), 40 * kDegree + r.d_phi);
    CHECK(direction / kDegree < 0.4);
    CHECK(std::abs(r.d_phi / kDegree - (phi - 40)) < 1.5);
    CHECK(r.alignment.alpha / kDegree == Approx(turn / kDegree).margin(0.3));
    CHECK(r.alignment.u == Approx(kCamera.cx()).margin(0.2));
    CHECK(r.alignment.v == Approx(kCamera.cy()).margin(0.2));
    CHECK(r.alignment.scale == Approx(1.0).margin(0.01));
    CHECK(r.correlation > 0.99);
  }
}

TEST_CASE("view interpolation: the query's own in-plane turn, shift and size do not change theta and phi") {
  const ViewPatchOptions o = small_patches();
  const std::vector<ViewAppearance> a = view_appearances(grid_views(o), o);
  const ViewAppearance& centre = a[4];
  const Pose centre_pose = view_pose(20 * kDegree, 40 * kDegree);
  const Pose truth = view_pose(24 * kDegree, 43 * kDegree);
  const cv::Mat image = render_plane(kCamera, truth);
  const double turn = view_twist(truth, centre_pose);
  const ViewInterpolation plain =
      interpolate_view(blurred_patch_source(image, o.blur), centre, {kCamera.cx(), kCamera.cy(), turn, 1.0}, o);
  REQUIRE(plain.accepted);
  // The image turned by 25 deg about a point off its centre, moved and enlarged.
  const double alpha = 25 * kDegree, scale = 1.08;
  const cv::Point2f pivot(float(kCamera.cx() + 3), float(kCamera.cy() - 2));
  const cv::Mat m = cv::getRotationMatrix2D(pivot, -alpha / kDegree, scale);
  cv::Mat moved;
  cv::warpAffine(image, moved, m, image.size(), cv::INTER_CUBIC, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  const cv::Point2d centre_pixel(m.at<double>(0, 0) * kCamera.cx() + m.at<double>(0, 1) * kCamera.cy() + m.at<double>(0, 2),
                                 m.at<double>(1, 0) * kCamera.cx() + m.at<double>(1, 1) * kCamera.cy() + m.at<double>(1, 2));
  const ViewInterpolation r = interpolate_view(blurred_patch_source(moved, o.blur * scale), centre,
                                               {centre_pixel.x + 1, centre_pixel.y + 1, turn + alpha - kDegree, scale}, o);
  REQUIRE(r.accepted);
  CHECK(r.d_theta / kDegree == Approx(plain.d_theta / kDegree).margin(0.2));
  CHECK(r.d_phi / kDegree == Approx(plain.d_phi / kDegree).margin(0.3));
  CHECK(r.alignment.alpha / kDegree == Approx((plain.alignment.alpha + alpha) / kDegree).margin(0.2));
  CHECK(r.alignment.scale == Approx(plain.alignment.scale * scale).margin(0.01));
  CHECK(r.alignment.u == Approx(centre_pixel.x).margin(0.3));
  CHECK(r.alignment.v == Approx(centre_pixel.y).margin(0.3));
}

TEST_CASE("view interpolation refuses a query that is not the object") {
  const ViewPatchOptions o = small_patches();
  const std::vector<ViewAppearance> a = view_appearances(grid_views(o), o);
  cv::Mat noise(kCamera.height, kCamera.width, CV_8U);
  cv::RNG(7).fill(noise, cv::RNG::UNIFORM, 0, 255);
  const ViewInterpolation r =
      interpolate_view(blurred_patch_source(noise, o.blur), a[4], {kCamera.cx(), kCamera.cy(), 0.0, 1.0}, o);
  CHECK(!r.accepted);
}
