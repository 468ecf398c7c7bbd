#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <set>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "knowledge_test_settings.hpp"
#include "support/scratch_files.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/knowledge/nearest_view_estimator.hpp"
#include "visatec/knowledge/sim_objects.hpp"

using namespace visatec;
using namespace visatec::knowledge;
namespace fs = std::filesystem;

namespace {

constexpr double kDegree = M_PI / 180.0;

// One socket base for the whole file: theta 0-40 in 20 deg, phi 0-180 in 60 deg.
const fs::path& socket_base() {
  static const fs::path folder = [] {
    const auto dir = test::scratch_folder("knowledge/nearest_view_" + std::to_string(::getpid()));
    auto s = test::small_training(dir / "socket", 128, 96);
    s.grid.theta_to = 40 * kDegree;
    s.grid.phi_to = 180 * kDegree;
    s.grid.phi_step = 60 * kDegree;
    train_object(s);
    return s.knowledge;
  }();
  return folder;
}

cv::Mat view_image(std::size_t id) { return cv::imread(view_image_file(socket_base(), id).string()); }

// The estimator without the refinement between grid neighbours: on a grid this
// coarse (60 deg in phi) the parabola through the neighbours' correlations
// moves an exact hit by up to half a step.
std::unique_ptr<TrainableEstimator> nearest_only() {
  auto estimator = load_estimator(socket_base(), "ncc_nearest_view");
  auto& nearest = dynamic_cast<NearestViewEstimator&>(*estimator);
  NearestViewOptions options = nearest.options();
  options.interpolate = false;
  nearest.set_options(options);
  return estimator;
}

}  // namespace

TEST_CASE("the region's disc template is zero-mean, unit-norm and follows an in-plane rotation") {
  cv::Mat image(80, 80, CV_8U, cv::Scalar(0));
  cv::rectangle(image, cv::Rect(20, 30, 40, 12), cv::Scalar(200), cv::FILLED);
  cv::rectangle(image, cv::Rect(20, 30, 8, 12), cv::Scalar(90), cv::FILLED);
  const ObjectRegion region = find_object_region(image, 25);
  REQUIRE(region.found);
  CHECK(region.area == 480);
  const cv::Mat disc = disc_template(image, region, 0, 32);
  CHECK(cv::norm(disc) == Approx(1));
  CHECK(cv::sum(disc)[0] == Approx(0).margin(1e-5));
  // The image turned by 90 deg about the region's centroid matches the disc turned back.
  cv::Mat turned;
  const cv::Mat rotation = cv::getRotationMatrix2D(region.centroid, -90, 1.0);  // OpenCV: positive = counter-clockwise
  cv::warpAffine(image, turned, rotation, image.size(), cv::INTER_NEAREST);
  const ObjectRegion turned_region = find_object_region(turned, 25);
  const cv::Mat back = disc_template(turned, turned_region, M_PI / 2, 32);
  CHECK(disc.dot(back) > 0.97);
  CHECK(disc.dot(disc_template(turned, turned_region, 0, 32)) < 0.5);
}

TEST_CASE("on a training view the estimator finds that view, its pose and the reference point") {
  const auto estimator = nearest_only();
  const KnowledgeBase base = read_knowledge_base(socket_base());
  REQUIRE(base.views.size() == 12);
  for (std::size_t id : {std::size_t(0), std::size_t(5), std::size_t(10)}) {
    const KnowledgeView& view = base.views[id];
    CameraModel camera = base.camera;
    const ObjectHypotheses h = estimator->estimate(view_image(id), camera, 5);
    REQUIRE(h.ranked.size() == 5);
    INFO("view " << id);
    const ObjectHypothesis& best = h.ranked[0];
    CHECK(best.object == "power_socket");
    CHECK(best.algorithm == "ncc_nearest_view");
    CHECK(best.confidence > 0.99);
    CHECK(best.confidence >= h.ranked[1].confidence);
    CHECK(best.theta == view.label.theta);
    if (view.label.theta > 0) CHECK(best.phi == view.label.phi);
    CHECK(std::abs(best.alpha) < 2 * kDegree);
    CHECK(best.scale == Approx(1).margin(0.01));
    const cv::Point2d reference = camera.project(view.cMo.translation);
    CHECK(std::hypot(best.u - reference.x, best.v - reference.y) < 1.0);
    CHECK(translation_distance(best.cMo, view.cMo) < 0.005);
    CHECK(rotation_distance(best.cMo, view.cMo) < 2 * kDegree);
  }
}

TEST_CASE("an image turned in its plane and scaled gives alpha and scale") {
  const auto estimator = nearest_only();
  const KnowledgeBase base = read_knowledge_base(socket_base());
  const std::size_t id = 5;  // theta 20, phi 60
  const cv::Mat image = view_image(id);
  const cv::Point2d centre(base.camera.cx(), base.camera.cy());
  cv::Mat turned;
  // Image rotation by +30 deg in the estimator's sense (x toward y, i.e.
  // clockwise on screen) and 80 % size, about the image centre.
  cv::warpAffine(image, turned, cv::getRotationMatrix2D(centre, -30, 0.8), image.size(), cv::INTER_LINEAR);
  const ObjectHypotheses h = estimator->estimate(turned, base.camera, 1);
  REQUIRE(h.ranked.size() == 1);
  const ObjectHypothesis& best = h.ranked[0];
  CHECK(best.alpha == Approx(30 * kDegree).margin(3 * kDegree));
  CHECK(best.scale == Approx(0.8).margin(0.03));
  CHECK(std::hypot(best.u - centre.x, best.v - centre.y) < 1.5);
  // Turning the object in the image plane turns cMo about the optical axis;
  // scaling it down moves it away.
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(30 * kDegree, Eigen::Vector3d::UnitZ()).toRotationMatrix() * base.views[id].cMo.rotation_matrix();
  CHECK(Eigen::AngleAxisd(expected.transpose() * best.cMo.rotation_matrix()).angle() < 3 * kDegree);
  CHECK(best.cMo.translation.z() == Approx(0.35 / 0.8).epsilon(0.04));
}

TEST_CASE("a saved estimator loads and estimates the same; a broken database names its file") {
  const auto dir = test::scratch_folder("knowledge/nearest_view_files");
  const auto estimator = load_estimator(socket_base(), "ncc_nearest_view");
  estimator->save(dir / "copy.db");
  NearestViewEstimator loaded("power_socket");
  loaded.load(dir / "copy.db");
  CHECK(loaded.trained_views() == 12);
  const KnowledgeBase base = read_knowledge_base(socket_base());
  const auto a = estimator->estimate(view_image(7), base.camera, 3);
  const auto b = loaded.estimate(view_image(7), base.camera, 3);
  REQUIRE(a.ranked.size() == b.ranked.size());
  for (std::size_t i = 0; i < a.ranked.size(); ++i) {
    CHECK(a.ranked[i].theta == b.ranked[i].theta);
    CHECK(a.ranked[i].confidence == b.ranked[i].confidence);
  }
  NearestViewEstimator other("milk_carton");
  CHECK_THROWS_WITH(other.load(dir / "copy.db"),
                    Catch::Contains("copy.db") && Catch::Contains("was trained on 'power_socket'"));
  const std::string bytes = test::read_file(dir / "copy.db");
  std::ofstream(dir / "cut.db", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  CHECK_THROWS_WITH(loaded.load(dir / "cut.db"), Catch::Contains("cut.db") && Catch::Contains("truncated"));
  CHECK(loaded.trained_views() == 12);  // a failed load keeps what it had
  CHECK_THROWS_WITH(reference_estimators().make("magic", "x"),
                    Catch::Contains("unknown trainable estimator 'magic'") && Catch::Contains("ncc_nearest_view"));
  CHECK_THROWS_WITH(reference_estimators().add(NearestViewEstimator::kName, {}), Catch::Contains("added twice"));
}

TEST_CASE("an image without the object gives no hypotheses") {
  const auto estimator = load_estimator(socket_base(), "ncc_nearest_view");
  CHECK(estimator->estimate(cv::Mat(96, 128, CV_8UC3, cv::Scalar::all(3)), CameraModel::from_fov(128, 96, 0.7)).empty());
}

TEST_CASE("every sim object trains with its own id") {
  const auto dir = test::scratch_folder("knowledge/every_object");
  for (const SimObject& object : sim_objects()) {
    auto s = test::small_training(dir / object.name, 64, 48);
    s.object = object.name;
    s.grid.theta_to = 0;
    s.grid.phi_to = 0;
    s.grid.distance = 0.5;
    train_object(s);
    const KnowledgeBase base = read_knowledge_base(s.knowledge);
    CHECK(base.object_id == object.id);
    CHECK(read_scene_gt(test::read_file(s.knowledge / "scene_gt.json"), "gt", object.id).size() == 1);
    const cv::Mat view = cv::imread(view_image_file(s.knowledge, 0).string(), cv::IMREAD_GRAYSCALE);
    CHECK(cv::countNonZero(view > 25) > 50);
  }
  std::set<int> ids;
  for (const auto& o : sim_objects()) ids.insert(o.id);
  CHECK(ids.size() == sim_objects().size());
}
