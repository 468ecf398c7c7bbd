// The log-polar estimator and the 2D algorithm on a few small renders of the
// power socket (160x120; theta 0 and 20 deg, phi 0 and 90 deg).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "knowledge/knowledge_test_settings.hpp"
#include "support/scratch_files.hpp"
#include "synthetic_views.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/training.hpp"
#include "visatec/pose/log_polar_estimator.hpp"
#include "visatec/pose/pose_errors.hpp"
#include "visatec/pose/pose_estimators.hpp"
#include "visatec/pose/two_d_estimator.hpp"

using namespace visatec;
using namespace visatec::pose;
namespace fs = std::filesystem;

namespace {

constexpr double kDegree = M_PI / 180.0;

const fs::path& socket_base() {
  static const fs::path folder = [] {
    const auto dir = test::scratch_folder("pose/rendered_" + std::to_string(::getpid()));
    auto s = test::small_training(dir / "socket", 160, 120);
    s.catalog = pose_estimators();
    s.estimators = {LogPolarEstimator::kName, TwoDEstimator::kName};
    s.contact_sheet = false;
    knowledge::train_object(s);
    return s.knowledge;
  }();
  return folder;
}

cv::Mat view_image(std::size_t id) { return cv::imread(knowledge::view_image_file(socket_base(), id).string()); }

}  // namespace

TEST_CASE("log-polar on renders: every training view returns its own pose") {
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(socket_base());
  REQUIRE(base.views.size() == 4);
  const auto estimator = knowledge::load_estimator(socket_base(), LogPolarEstimator::kName, pose_estimators());
  CHECK(estimator->trained_views() == 4);
  for (const auto& view : base.views) {
    CAPTURE(view.id, view.label.theta / kDegree, view.label.phi / kDegree);
    const ObjectHypotheses h = estimator->estimate(view_image(view.id), base.camera, 5);
    REQUIRE_FALSE(h.empty());
    const ObjectHypothesis& best = h.ranked.front();
    // At the pole phi and alpha are one rotation: the pose is what must agree.
    CHECK(pose::angular_error(best.cMo, view.cMo) < 0.5 * kDegree);
    CHECK(pose::position_error(best.cMo, view.cMo) < 0.002);
    CHECK(std::abs(best.theta - view.label.theta) < 0.5 * kDegree);
    if (view.label.theta > 0) CHECK(std::abs(best.phi - view.label.phi) < 0.5 * kDegree);
  }
}

TEST_CASE("2D on renders: the view at the pole, turned by phi or by warpAffine, gives alpha and position") {
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(socket_base());
  const auto estimator = knowledge::load_estimator(socket_base(), TwoDEstimator::kName, pose_estimators());
  const auto& two_d = dynamic_cast<const TwoDEstimator&>(*estimator);
  REQUIRE(two_d.trained_view_id() == 0);  // theta 0, phi 0
  const cv::Point2d reference = base.camera.project(base.views[0].cMo.translation);
  {
    const ObjectHypotheses h = two_d.estimate(view_image(0), base.camera, 1);
    REQUIRE_FALSE(h.empty());
    CHECK(std::abs(h.ranked[0].alpha) < 0.5 * kDegree);
    CHECK(std::hypot(h.ranked[0].u - reference.x, h.ranked[0].v - reference.y) < 0.5);
    CHECK(h.ranked[0].confidence > 0.8);
  }
  {
    // View 1 is the pole at phi = 90 deg: the trained view turned by 90 deg,
    // so the 2D hypothesis is that view's full pose.
    REQUIRE(base.views[1].label.phi == Approx(90 * kDegree));
    const ObjectHypotheses h = two_d.estimate(view_image(1), base.camera, 1);
    REQUIRE_FALSE(h.empty());
    CHECK(std::abs(std::remainder(h.ranked[0].alpha - 90 * kDegree, 2 * M_PI)) < 0.5 * kDegree);
    CHECK(pose::angular_error(h.ranked[0].cMo, base.views[1].cMo) < 0.5 * kDegree);
  }
  {
    const double alpha = -25 * kDegree;
    const ObjectHypotheses h = two_d.estimate(test::turned(view_image(0), reference, alpha), base.camera, 1);
    REQUIRE_FALSE(h.empty());
    CHECK(std::abs(std::remainder(h.ranked[0].alpha - alpha, 2 * M_PI)) < 0.5 * kDegree);
    CHECK(std::hypot(h.ranked[0].u - reference.x, h.ranked[0].v - reference.y) < 0.5);
  }
}
