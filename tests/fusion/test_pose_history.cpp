#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "visatec/fusion/pose_history.hpp"
#include "visatec/knowledge/view_coordinates.hpp"
#include "visatec/pose/pose_errors.hpp"

using namespace visatec;
using namespace visatec::fusion;

namespace {

constexpr double kDegree = M_PI / 180.0;

CameraModel camera_at(const Pose& wMc) {
  CameraModel camera = CameraModel::from_fov(320, 240, 40 * kDegree);
  camera.wMc = wMc;
  return camera;
}

ObjectHypotheses one(const Pose& cMo, double confidence, const CameraModel& camera) {
  ObjectHypothesis h;
  h.object = "power_socket";
  h.algorithm = "tensor";
  h.cMo = cMo;
  knowledge::set_view_labels(h, camera);
  h.confidence = confidence;
  ObjectHypotheses out;
  out.ranked.push_back(h);
  return out;
}

// Looking down from `height` above (x, y), turned by yaw about the vertical.
Pose looking_down(double x, double y, double height, double yaw) {
  Eigen::Isometry3d wMc = Eigen::Isometry3d::Identity();
  wMc.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  wMc.translation() = Eigen::Vector3d(x, y, height);
  return Pose::from_isometry(wMc);
}

}  // namespace

TEST_CASE("eq. 4.15 moves an estimate to another camera as poses composed by hand") {
  const Pose wMo = Pose::from_array({0.05, -0.02, 0.03, 0, 0, 0.4});
  const Pose wMc1 = looking_down(0.2, -0.1, 0.45, 0.1);
  const Pose wMc2 = looking_down(0.06, -0.03, 0.40, -0.3);
  const Pose c1Mo = wMc1.inverse() * wMo;
  const Pose c2Mo = transfer_to_camera(c1Mo, wMc1, wMc2);
  const Pose expected = wMc2.inverse() * wMo;
  CHECK(translation_distance(c2Mo, expected) < 1e-12);
  CHECK(rotation_distance(c2Mo, expected) < 1e-12);

  // The hypotheses' labels follow: the object seen from straight above its
  // reference point is at the principal point.
  const Pose above = looking_down(0.05, -0.02, 0.43, 0.4);
  const ObjectHypotheses moved = transfer_to_camera(one(c1Mo, 0.8, camera_at(wMc1)), wMc1, camera_at(above));
  CHECK(moved.ranked[0].u == Approx(camera_at(above).cx()).margin(1e-9));
  CHECK(moved.ranked[0].v == Approx(camera_at(above).cy()).margin(1e-9));
  CHECK(moved.ranked[0].theta == Approx(0).margin(1e-6));
  CHECK(moved.ranked[0].confidence == 0.8);
  CHECK_THROWS_WITH(transfer_to_camera(moved, wMc1, CameraModel::from_fov(320, 240, 1.0)), Catch::Contains("no pose wMc"));
}

TEST_CASE("history weights: the forget factor to the power of the age, old views dropped") {
  PoseHistory history({0.7, 3});
  const Pose wMo = Pose::from_array({0.0, 0.0, 0.0, 0, 0, 0.2});
  for (int step = 1; step <= 4; ++step) {
    const Pose wMc = looking_down(0.01 * step, 0.0, 0.4, 0.0);
    history.add(step, camera_at(wMc), {one(wMc.inverse() * wMo, 1.0, camera_at(wMc))});
  }
  CHECK(history.size() == 3);
  const std::vector<Cue> cues = history.cues();
  REQUIRE(cues.size() == 3);
  CHECK(cues[0].weight == Approx(0.49));
  CHECK(cues[1].weight == Approx(0.7));
  CHECK(cues[2].weight == 1.0);
  // Every cue, moved to the newest camera, is the same object pose there.
  const Pose expected = looking_down(0.04, 0.0, 0.4, 0.0).inverse() * wMo;
  for (const Cue& c : cues) CHECK(translation_distance(c.hypotheses.ranked[0].cMo, expected) < 1e-12);
  // All agree with confidence 1: the fused confidence is 1 of all their
  // weight, and clamped to 1 against the current view's alone.
  const CameraModel now = camera_at(looking_down(0.04, 0.0, 0.4, 0.0));
  ObjectHypotheses fused = integrate_cues(cues, now);
  REQUIRE(fused.ranked.size() == 1);
  CHECK(fused.ranked[0].confidence == Approx(1.0));
  CHECK(history.current_weight() == 1.0);
  fused = integrate_cues(cues, now, {}, history.current_weight());
  CHECK(fused.ranked[0].confidence == 1.0);
  CHECK(history.weight(2) == Approx(0.49));

  CHECK_THROWS_WITH(history.add(4, camera_at(expected), {}), Catch::Contains("not after step 4"));
  CHECK_THROWS_WITH(history.add(5, CameraModel::from_fov(320, 240, 1.0), {}), Catch::Contains("no pose wMc"));
  CHECK_THROWS_WITH(PoseHistory({1.5, 3}), Catch::Contains("forget_factor"));
}

TEST_CASE("history over five views cuts the error of noisy estimates from a moving camera") {
  // An object seen from a camera moving towards it; each view's estimate is
  // the truth with unbiased noise (2 deg, 3 px, 1 cm). Integrated over 5
  // views the error must fall clearly (seed 4.5.3: by 42 % in the mean).
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Pose wMo = Pose::from_array({0.02, 0.01, 0.03, 0, 0, 0.5});
  PoseHistory history({0.7, 5});
  double single_error = 0, history_error = 0;
  int counted = 0;
  for (int step = 0; step < 60; ++step) {
    const Pose wMc = looking_down(0.02 + 0.1 * std::cos(0.1 * step), 0.01 + 0.1 * std::sin(0.1 * step), 0.4, 0.02 * step);
    const CameraModel camera = camera_at(wMc);
    const Pose truth = wMc.inverse() * wMo;
    knowledge::ViewCoordinates view = knowledge::view_from_cMo(truth, camera);
    view.u += 3 * noise(random);
    view.v += 3 * noise(random);
    view.depth += 0.01 * noise(random);
    Eigen::Isometry3d noisy = knowledge::cMo_from_view(view, camera).to_isometry();
    const Eigen::Vector3d axis(noise(random), noise(random), noise(random));
    noisy.linear() = noisy.linear() * Eigen::AngleAxisd(2 * kDegree * noise(random), axis.normalized()).toRotationMatrix();
    const ObjectHypotheses estimate = one(Pose::from_isometry(noisy), 0.8, camera);
    history.add(step, camera, {estimate});
    MultiCueOptions options;
    options.rotation_bandwidth = 10 * kDegree;
    options.position_bandwidth = 20;
    options.depth_bandwidth = 0.05;
    const ObjectHypotheses fused = integrate_cues(history.cues(), camera, options);
    REQUIRE(!fused.empty());
    if (step < 5) continue;
    single_error += pose::angular_error(estimate.ranked[0].cMo, truth);
    history_error += pose::angular_error(fused.ranked[0].cMo, truth);
    ++counted;
  }
  CAPTURE(single_error / counted / kDegree, history_error / counted / kDegree);
  CHECK(history_error < 0.7 * single_error);
}
