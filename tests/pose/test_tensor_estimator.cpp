#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/global_control.h>

#include "knowledge/knowledge_test_settings.hpp"
#include "support/scratch_files.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/pose/kd_tree.hpp"
#include "visatec/pose/optimal_view.hpp"
#include "visatec/pose/pose_estimators.hpp"
#include "visatec/pose/similarity_2d.hpp"
#include "visatec/pose/tensor_estimator.hpp"

using namespace visatec;
using namespace visatec::pose;
namespace fs = std::filesystem;

namespace {

constexpr double kDegree = M_PI / 180.0;

// One socket base for the file, trained with the tensor estimator: theta 0-40
// in 20 deg, phi 0-180 in 60 deg (12 views, 128x96).
const fs::path& socket_base() {
  static const fs::path folder = [] {
    const auto dir = test::scratch_folder("pose/tensor_" + std::to_string(::getpid()));
    auto s = test::small_training(dir / "socket", 128, 96);
    s.grid.theta_to = 40 * kDegree;
    s.grid.phi_to = 180 * kDegree;
    s.grid.phi_step = 60 * kDegree;
    s.catalog = pose_estimators();
    s.estimators = {TensorEstimator::kName};
    s.contact_sheet = false;
    knowledge::train_object(s);
    return s.knowledge;
  }();
  return folder;
}

cv::Mat view_image(std::size_t id) { return cv::imread(knowledge::view_image_file(socket_base(), id).string()); }

}  // namespace

TEST_CASE("the k-d tree finds the same nearest points as a brute-force search") {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> uniform(-1, 1);
  const int dimensions = 6;
  std::vector<float> points(3000 * dimensions);
  for (float& x : points) x = uniform(random);
  for (int i = 0; i < 6; ++i) points[std::size_t(100 * dimensions + i)] = points[std::size_t(i)];  // a duplicate
  const KdTree tree(points, dimensions);
  REQUIRE(tree.size() == 3000);
  std::vector<std::pair<std::size_t, float>> found;
  for (int q = 0; q < 50; ++q) {
    std::array<float, 6> query;
    for (float& x : query) x = uniform(random);
    if (q == 0) std::copy(points.begin(), points.begin() + 6, query.begin());
    std::vector<std::pair<float, std::size_t>> all;
    for (std::size_t i = 0; i < 3000; ++i) {
      float d2 = 0;
      for (int d = 0; d < dimensions; ++d) d2 += std::pow(points[i * dimensions + std::size_t(d)] - query[std::size_t(d)], 2.0f);
      all.push_back({d2, i});
    }
    std::sort(all.begin(), all.end());
    tree.nearest(query.data(), 7, 10.0f, found);
    REQUIRE(found.size() == 7);
    for (std::size_t k = 0; k < 7; ++k) {
      CHECK(found[k].first == all[k].second);
      CHECK(found[k].second == all[k].first);
    }
    // A radius keeps only the points within it.
    const float radius = std::sqrt(all[3].first) + 1e-6f;
    tree.nearest(query.data(), 7, radius, found);
    CHECK(found.size() == 4);
  }
  tree.nearest(points.data(), 2, 1.0f, found);
  REQUIRE(found.size() == 2);
  CHECK(found[0].first == 0);  // ties by the lower row
  CHECK(found[1].first == 100);
}

TEST_CASE("eq. 4.10: the similarity of two point pairs is the one that made them") {
  const Similarity2D truth{1.7, 35 * kDegree, {12.5, -4.0}};
  const cv::Point2d p1(3, 4), p2(-10, 20), p3(7, -8);
  const Similarity2D found = similarity_from_pairs(p1, p2, truth.apply(p1), truth.apply(p2));
  CHECK(found.scale == Approx(1.7));
  CHECK(found.angle == Approx(35 * kDegree));
  CHECK(found.translation.x == Approx(12.5));
  CHECK(found.translation.y == Approx(-4.0));
  CHECK(cv::norm(found.apply(p3) - truth.apply(p3)) < 1e-9);
  // Image axes: x right, y down; +90 deg takes x to y.
  const Similarity2D quarter = similarity_from_pairs({0, 0}, {1, 0}, {5, 5}, {5, 7});
  CHECK(quarter.angle == Approx(M_PI / 2));
  CHECK(quarter.scale == Approx(2));
  CHECK(similarity_from_pairs({1, 1}, {1, 1}, {0, 0}, {1, 0}).scale == 0);
}

TEST_CASE("doublet descriptors: swapped and wrapped doublets are near each other") {
  const DoubletDescriptor a = doublet_descriptor(1.0, 2.0, M_PI - 0.01, -0.5);
  const DoubletDescriptor b = doublet_descriptor(1.0, 2.0, -M_PI + 0.01, -0.5);
  float d2 = 0;
  for (int i = 0; i < 6; ++i) d2 += (a[std::size_t(i)] - b[std::size_t(i)]) * (a[std::size_t(i)] - b[std::size_t(i)]);
  CHECK(std::sqrt(d2) == Approx(0.02).margin(1e-4));
}

TEST_CASE("votes with known modes: two objects, one across alpha's wrap, among scattered votes") {
  TensorEstimatorOptions options;
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0, 1);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<PoseVote> votes;
  // Object A: theta 20, phi 60, alpha 179 deg (votes on both sides of +-180), at (100, 80), scale 1.2: 60 votes.
  for (int i = 0; i < 60; ++i) {
    PoseVote v;
    v.theta = (20 + noise(random)) * kDegree;
    v.phi = (60 + noise(random)) * kDegree;
    v.alpha = (179 + 2 * noise(random)) * kDegree;
    v.u = 100 + noise(random), v.v = 80 + noise(random);
    v.log_scale = std::log(1.2) + 0.02 * noise(random);
    v.view = 1;
    v.feature = votes.size();
    votes.push_back(v);
  }
  // Object B: theta 30, phi 120, alpha -30 deg at (250, 160), scale 0.8: 30 votes.
  for (int i = 0; i < 30; ++i) {
    PoseVote v;
    v.theta = (30 + noise(random)) * kDegree;
    v.phi = (120 + noise(random)) * kDegree;
    v.alpha = (-30 + 2 * noise(random)) * kDegree;
    v.u = 250 + noise(random), v.v = 160 + noise(random);
    v.log_scale = std::log(0.8) + 0.02 * noise(random);
    v.view = 2;
    v.feature = votes.size();
    votes.push_back(v);
  }
  // 300 scattered votes over the whole space.
  for (int i = 0; i < 300; ++i) {
    PoseVote v;
    v.theta = uniform(random) * 40 * kDegree;
    v.phi = uniform(random) * M_PI;
    v.alpha = (uniform(random) * 2 - 1) * M_PI;
    v.u = uniform(random) * 320, v.v = uniform(random) * 240;
    v.log_scale = (uniform(random) * 2 - 1) * std::log(2.0);
    v.view = 3;
    v.feature = votes.size();
    votes.push_back(v);
  }
  const auto modes = cluster_tensor_votes(votes, options);
  REQUIRE(modes.size() >= 2);
  const PoseVoteMode& a = modes[0];
  CHECK(a.theta / kDegree == Approx(20).margin(1));
  CHECK(a.phi / kDegree == Approx(60).margin(1));
  CHECK(std::abs(std::remainder(a.alpha - 179 * kDegree, 2 * M_PI)) < 1.5 * kDegree);
  CHECK(a.u == Approx(100).margin(1));
  CHECK(a.v == Approx(80).margin(1));
  CHECK(a.scale == Approx(1.2).epsilon(0.02));
  CHECK(a.dominant_view == 1);
  CHECK(a.votes.size() >= 58);
  CHECK(a.features == a.votes.size());  // every vote its own feature here
  const PoseVoteMode& b = modes[1];
  CHECK(b.theta / kDegree == Approx(30).margin(1));
  CHECK(b.alpha / kDegree == Approx(-30).margin(1.5));
  CHECK(b.u == Approx(250).margin(1));
  CHECK(b.dominant_view == 2);
  CHECK(a.support > b.support);
  CHECK(b.support > 20);
  // Scattered votes give no mode near the objects' support.
  if (modes.size() > 2) CHECK(modes[2].support < 0.25 * b.support);
  CHECK(cluster_tensor_votes(votes, options, 1).size() == 1);
  CHECK(cluster_tensor_votes({}, options).empty());
}

TEST_CASE("the tensor estimator on its training views returns their labels, alpha 0 and scale 1") {
  const auto estimator = knowledge::load_estimator(socket_base(), TensorEstimator::kName, pose_estimators());
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(socket_base());
  REQUIRE(base.views.size() == 12);
  for (std::size_t id : {std::size_t(4), std::size_t(6), std::size_t(11)}) {  // theta 20 and 40
    const knowledge::KnowledgeView& view = base.views[id];
    const ObjectHypotheses h = estimator->estimate(view_image(id), base.camera, 5);
    REQUIRE(!h.empty());
    INFO("view " << id);
    const ObjectHypothesis& best = h.ranked[0];
    CHECK(best.algorithm == "tensor");
    CHECK(best.object == "power_socket");
    CHECK(std::abs(best.theta - view.label.theta) < 0.5 * kDegree);
    CHECK(std::abs(best.phi - view.label.phi) < 0.5 * kDegree);
    CHECK(std::abs(best.alpha) < 1 * kDegree);
    CHECK(best.scale == Approx(1).margin(0.02));
    CHECK(best.confidence > 0.5);
    CHECK(best.confidence <= 1);
    const cv::Point2d reference = base.camera.project(view.cMo.translation);
    CHECK(std::hypot(best.u - reference.x, best.v - reference.y) < 1.0);
    CHECK(translation_distance(best.cMo, view.cMo) < 0.005);
    CHECK(rotation_distance(best.cMo, view.cMo) < 1 * kDegree);
    for (std::size_t k = 1; k < h.ranked.size(); ++k) CHECK(h.ranked[k].confidence <= h.ranked[k - 1].confidence);
  }
}

TEST_CASE("two objects in one image: the tensor estimator's first two hypotheses are one on each") {
  // Two training views side by side (theta 20, phi 60 and theta 40, phi 120),
  // the second's reference point 128 px right of where it was trained.
  const auto estimator = knowledge::load_estimator(socket_base(), TensorEstimator::kName, pose_estimators());
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(socket_base());
  auto& tensor = dynamic_cast<TensorEstimator&>(*estimator);
  CHECK(!tensor.ranks_by_location());
  tensor.set_rank_by_location(true);
  CHECK(tensor.object_radius() > 10);
  CHECK(tensor.object_radius() < 64);
  cv::Mat pair;
  cv::hconcat(view_image(5), view_image(10), pair);
  const ObjectHypotheses h = estimator->estimate(pair, base.camera, 5);
  REQUIRE(h.ranked.size() >= 2);
  const cv::Point2d left = base.camera.project(base.views[5].cMo.translation);
  const cv::Point2d right = base.camera.project(base.views[10].cMo.translation) + cv::Point2d(128, 0);
  auto near = [](const ObjectHypothesis& x, cv::Point2d p) { return std::hypot(x.u - p.x, x.v - p.y) < 3; };
  CHECK(((near(h.ranked[0], left) && near(h.ranked[1], right)) || (near(h.ranked[0], right) && near(h.ranked[1], left))));
  for (const ObjectHypothesis& x : {h.ranked[0], h.ranked[1]}) {
    const bool on_left = near(x, left);
    CHECK(std::abs(x.theta - (on_left ? 20 : 40) * kDegree) < 1 * kDegree);
  }
}

TEST_CASE("the tensor estimator follows an in-plane rotation and a scale of the image") {
  const auto estimator = knowledge::load_estimator(socket_base(), TensorEstimator::kName, pose_estimators());
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(socket_base());
  const std::size_t id = 5;  // theta 20, phi 60
  const cv::Point2d centre(base.camera.cx(), base.camera.cy());
  cv::Mat turned;
  cv::warpAffine(view_image(id), turned, cv::getRotationMatrix2D(centre, -30, 1.2), view_image(id).size(),
                 cv::INTER_LINEAR);
  const ObjectHypotheses h = estimator->estimate(turned, base.camera, 1);
  REQUIRE(h.ranked.size() == 1);
  const ObjectHypothesis& best = h.ranked[0];
  CHECK(best.alpha == Approx(30 * kDegree).margin(2 * kDegree));
  CHECK(best.scale == Approx(1.2).margin(0.04));
  CHECK(std::abs(best.theta - 20 * kDegree) < 1 * kDegree);
  CHECK(std::abs(best.phi - 60 * kDegree) < 1 * kDegree);
  const cv::Point2d reference = base.camera.project(base.views[id].cMo.translation);
  const cv::Point2d moved = centre + 1.2 * cv::Point2d((reference - centre).x * std::cos(30 * kDegree) -
                                                           (reference - centre).y * std::sin(30 * kDegree),
                                                       (reference - centre).x * std::sin(30 * kDegree) +
                                                           (reference - centre).y * std::cos(30 * kDegree));
  CHECK(std::hypot(best.u - moved.x, best.v - moved.y) < 1.5);
  CHECK(best.cMo.translation.z() == Approx(0.35 / 1.2).epsilon(0.04));
}

TEST_CASE("a saved tensor database loads and estimates identically; a broken one names its file") {
  const auto dir = test::scratch_folder("pose/tensor_files");
  const auto estimator = knowledge::load_estimator(socket_base(), TensorEstimator::kName, pose_estimators());
  estimator->save(dir / "copy.db");
  TensorEstimator loaded("power_socket");
  loaded.load(dir / "copy.db");
  CHECK(loaded.trained_views() == 12);
  CHECK(loaded.prototype_count() == dynamic_cast<const TensorEstimator&>(*estimator).prototype_count());
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(socket_base());
  for (std::size_t id : {std::size_t(3), std::size_t(8)}) {
    const auto a = estimator->estimate(view_image(id), base.camera, 5);
    const auto b = loaded.estimate(view_image(id), base.camera, 5);
    REQUIRE(a.ranked.size() == b.ranked.size());
    for (std::size_t i = 0; i < a.ranked.size(); ++i) {
      CHECK(a.ranked[i].theta == b.ranked[i].theta);
      CHECK(a.ranked[i].phi == b.ranked[i].phi);
      CHECK(a.ranked[i].alpha == b.ranked[i].alpha);
      CHECK(a.ranked[i].u == b.ranked[i].u);
      CHECK(a.ranked[i].confidence == b.ranked[i].confidence);
      CHECK(a.ranked[i].cMo.to_array() == b.ranked[i].cMo.to_array());
    }
  }
  loaded.save(dir / "again.db");
  CHECK(test::read_file(dir / "again.db") == test::read_file(dir / "copy.db"));

  TensorEstimator other("milk_carton");
  CHECK_THROWS_WITH(other.load(dir / "copy.db"),
                    Catch::Contains("copy.db") && Catch::Contains("was trained on 'power_socket'"));
  const std::string bytes = test::read_file(dir / "copy.db");
  std::ofstream(dir / "cut.db", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  CHECK_THROWS_WITH(loaded.load(dir / "cut.db"), Catch::Contains("cut.db") && Catch::Contains("truncated"));
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = char(flipped[flipped.size() / 2] ^ 0x5a);
  std::ofstream(dir / "flipped.db", std::ios::binary) << flipped;
  CHECK_THROWS_WITH(loaded.load(dir / "flipped.db"), Catch::Contains("flipped.db"));
  CHECK_THROWS_WITH(loaded.load(dir / "missing.db"), Catch::Contains("missing.db"));
  CHECK_THROWS_WITH(loaded.load(socket_base() / "ncc_nearest_view.db"), Catch::Contains("ncc_nearest_view.db"));
  CHECK(loaded.trained_views() == 12);  // a failed load keeps what it had
  TensorEstimatorOptions bad;
  bad.min_scale = 3;
  CHECK_THROWS_AS(TensorEstimator("x", bad), knowledge::KnowledgeError);
}

TEST_CASE("an image without the object gives no tensor hypothesis") {
  const auto estimator = knowledge::load_estimator(socket_base(), TensorEstimator::kName, pose_estimators());
  CHECK(estimator->estimate(cv::Mat(96, 128, CV_8UC3, cv::Scalar::all(3)), CameraModel::from_fov(128, 96, 0.7)).empty());
}

TEST_CASE("view trials: the tensor estimator on training images, with their true poses") {
  const auto estimator = knowledge::load_estimator(socket_base(), TensorEstimator::kName, pose_estimators());
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(socket_base());
  std::vector<TestView> tests;
  for (std::size_t id : {std::size_t(4), std::size_t(9)}) tests.push_back({id, view_image(id), base.views[id].cMo});
  tests.push_back({0, cv::Mat(96, 128, CV_8UC3, cv::Scalar::all(0)), base.views[0].cMo});  // nothing to see
  const auto trials = run_view_trials({estimator.get()}, tests, base.camera);
  REQUIRE(trials.size() == 3);
  CHECK(trials[0].estimator == "tensor");
  CHECK(trials[0].view == 4);
  CHECK(trials[0].error < 1 * kDegree);
  CHECK(trials[0].confidence > 0.5);
  CHECK(trials[2].error == Approx(M_PI));  // no hypothesis: the worst error
  CHECK(trials[2].confidence == 0);
  CHECK(choose_optimal_views(trials).overall.view != 0);
}

// The doublets' matches and the refinement's starts run in parallel and are
// joined in their order.
TEST_CASE("the tensor votes and estimate are the same on one thread as on several, bit for bit") {
  const auto estimator = knowledge::load_estimator(socket_base(), TensorEstimator::kName, pose_estimators());
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(socket_base());
  const cv::Point2d centre(base.camera.cx(), base.camera.cy());
  cv::Mat turned;  // the pole view turned: near the pole the first hypothesis has several starts
  cv::warpAffine(view_image(0), turned, cv::getRotationMatrix2D(centre, 25, 1.0), view_image(0).size());
  for (const cv::Mat& image : {view_image(0), turned, view_image(3), view_image(8)}) {
    const auto& tensor = dynamic_cast<const TensorEstimator&>(*estimator);
    ObjectHypotheses one;
    std::vector<PoseVote> one_votes;
    {
      tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
      one = estimator->estimate(image, base.camera, 5);
      one_votes = tensor.votes(image);
    }
    const ObjectHypotheses several = estimator->estimate(image, base.camera, 5);
    const std::vector<PoseVote> several_votes = tensor.votes(image);
    REQUIRE(one_votes.size() == several_votes.size());
    REQUIRE(!one_votes.empty());
    for (std::size_t i = 0; i < one_votes.size(); ++i) {
      CHECK(one_votes[i].feature == several_votes[i].feature);
      CHECK(one_votes[i].view == several_votes[i].view);
      CHECK(one_votes[i].u == several_votes[i].u);
      CHECK(one_votes[i].weight == several_votes[i].weight);
    }
    REQUIRE(!one.empty());
    REQUIRE(one.ranked.size() == several.ranked.size());
    for (std::size_t i = 0; i < one.ranked.size(); ++i) {
      CHECK(one.ranked[i].cMo.to_array() == several.ranked[i].cMo.to_array());
      CHECK(one.ranked[i].theta == several.ranked[i].theta);
      CHECK(one.ranked[i].phi == several.ranked[i].phi);
      CHECK(one.ranked[i].alpha == several.ranked[i].alpha);
      CHECK(one.ranked[i].confidence == several.ranked[i].confidence);
    }
  }
}
