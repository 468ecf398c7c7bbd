#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>

#include <opencv2/imgcodecs.hpp>

#include "support/scratch_files.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/pose/optimal_view.hpp"
#include "visatec/pose/pose_estimators.hpp"
#include "visatec/pose/two_d_estimator.hpp"
#include "visatec/knowledge/training.hpp"

using namespace visatec;
using namespace visatec::pose;
namespace fs = std::filesystem;

namespace {

constexpr double kDegree = M_PI / 180.0;

// A base with a 3 x 3 grid (theta and phi 0, 10, 20 deg), its views' images
// plain grey, and no real estimator: the scripted ones below.
fs::path scripted_base(const fs::path& folder, const std::vector<std::string>& estimators) {
  knowledge::KnowledgeBase base;
  base.object = "power_socket";
  base.object_id = 1;
  base.wMo = Pose::from_array({0.1, -0.05, 0, 0, 0, 0.3});
  base.camera = CameraModel::from_fov(32, 24, 40 * kDegree);
  base.render.scene = fs::path(VISATEC_SOURCE_DIR) / "sim/scenes/workplace.pov";
  knowledge::ViewGrid grid;
  grid.theta_to = grid.phi_to = 20 * kDegree;
  grid.theta_step = grid.phi_step = 10 * kDegree;
  base.grids = {grid};
  fs::create_directories(folder / "rgb");
  for (const knowledge::ViewLabel& label : knowledge::grid_views(grid)) {
    knowledge::KnowledgeView v;
    v.id = base.views.size();
    v.label = label;
    v.wMc = base.wMo * knowledge::half_sphere_view(label);
    v.cMo = v.wMc.inverse() * base.wMo;
    cv::imwrite(knowledge::view_image_file(folder, v.id).string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(200)));
    base.views.push_back(v);
  }
  for (const std::string& name : estimators) {
    base.estimators.push_back({name, 1, name + ".db"});
    std::ofstream(folder / (name + ".db")) << "untrained\n";
  }
  knowledge::write_knowledge_files(folder, base);
  return folder;
}

// An estimator whose angular error on each candidate is scripted: the test
// render fills candidate k's image with grey level k, and the estimate is the
// candidate's true cMo turned by errors[k] about the camera's x axis. The
// in-plane one remembers the view it was trained on (its grey level and label).
class ScriptedEstimator : public knowledge::TrainableEstimator {
 public:
  // `truths`: cMo of each test image, filled by the scripted render.
  ScriptedEstimator(std::string name, bool in_plane, const std::vector<Pose>* truths, std::vector<double> errors)
      : name_(std::move(name)), in_plane_(in_plane), truths_(truths), errors_(std::move(errors)) {}
  std::string name() const override { return name_; }
  std::uint32_t database_version() const override { return 1; }
  bool in_plane_only() const override { return in_plane_; }
  void train(const std::vector<knowledge::LabelledView>& views) override {
    for (const auto& v : views)
      if (v.optimal) grey_ = v.image.at<cv::Vec3b>(0, 0)[0], label_ = v.label, id_ = v.id, trained_ = true;
  }
  std::size_t trained_views() const override { return trained_ ? 1 : 0; }
  void save(const std::filesystem::path& file) const override {
    std::ofstream(file) << grey_ << " " << label_.theta << " " << label_.phi << " " << id_ << "\n";
  }
  void load(const std::filesystem::path& file) override {
    std::ifstream in(file);
    if (!(in >> grey_ >> label_.theta >> label_.phi >> id_)) grey_ = -1;
  }
  ObjectHypotheses estimate(const cv::Mat& image, const CameraModel&, std::size_t) const override {
    const std::size_t k = image.at<cv::Vec3b>(0, 0)[0];
    ObjectHypothesis h;
    h.algorithm = name_;
    h.confidence = 0.5;
    h.cMo = Pose::from_array({0, 0, 0, errors_.at(k), 0, 0}) * truths_->at(k);
    return {{h}};
  }
  int grey_ = -1;
  knowledge::ViewLabel label_;
  std::size_t id_ = 0;
  bool trained_ = false;

 private:
  std::string name_;
  bool in_plane_;
  const std::vector<Pose>* truths_;
  std::vector<double> errors_;
};

}  // namespace

TEST_CASE("the optimal view is the lowest mean error per estimator, overall the best estimator's") {
  const std::vector<ViewTrial> trials = {
      // estimator a: view 1 best by error (two trials, mean 0.02), view 2 most confident.
      {"a", 0, 0.5, 0.10}, {"a", 1, 0.6, 0.01}, {"a", 1, 0.6, 0.03}, {"a", 2, 0.9, 0.05},
      // estimator b: view 2 best by error (0.015 < a's 0.02), view 0 most confident.
      {"b", 0, 0.95, 0.20}, {"b", 1, 0.3, 0.04}, {"b", 2, 0.4, 0.015},
  };
  const OptimalViews by_error = choose_optimal_views(trials);
  REQUIRE(by_error.per_estimator.size() == 2);
  CHECK(by_error.per_estimator.at("a").view == 1);
  CHECK(by_error.per_estimator.at("a").error == Approx(0.02));
  CHECK(by_error.per_estimator.at("a").confidence == Approx(0.6));
  CHECK(by_error.per_estimator.at("b").view == 2);
  CHECK(by_error.overall.estimator == "b");
  CHECK(by_error.overall.view == 2);

  const OptimalViews by_confidence = choose_optimal_views(trials, OptimalViewCriterion::confidence);
  CHECK(by_confidence.per_estimator.at("a").view == 2);
  CHECK(by_confidence.per_estimator.at("b").view == 0);
  CHECK(by_confidence.overall.estimator == "b");
  CHECK(by_confidence.overall.view == 0);

  // Ties keep the lower view; no trials is an error.
  const OptimalViews tie = choose_optimal_views({{"c", 3, 0.5, 0.1}, {"c", 1, 0.5, 0.1}});
  CHECK(tie.overall.view == 1);
  CHECK_THROWS_AS(choose_optimal_views({}), std::invalid_argument);
}

TEST_CASE("the candidates of the optimal view lie in the middle of the grid cells, never on a training view") {
  const fs::path base = scripted_base(test::scratch_folder("pose/between_views") / "base", {});
  const knowledge::KnowledgeBase kb = knowledge::read_knowledge_base(base);
  const std::vector<knowledge::ViewLabel> between = views_between_training_views(kb);
  REQUIRE(between.size() == 4);  // 2 x 2 cells
  CHECK(between[0].theta == Approx(5 * kDegree));
  CHECK(between[0].phi == Approx(5 * kDegree));
  CHECK(between[3].theta == Approx(15 * kDegree));
  CHECK(between[3].phi == Approx(15 * kDegree));
  for (const auto& v : between) {
    double nearest = M_PI;
    for (const auto& w : kb.views) nearest = std::min(nearest, view_direction_angle(v, w.label));
    // At least half a step in theta from every row, at most half the cell's diagonal.
    CHECK(nearest >= 5 * kDegree - 1e-9);
    CHECK(nearest <= 7.1 * kDegree);
    CHECK(v.distance == Approx(0.4));
  }
  CHECK(view_direction_angle({0, 0}, {10 * kDegree, 1.0}) == Approx(10 * kDegree));
  CHECK(view_direction_angle({0, 0.5}, {0, 2.0}) == Approx(0).margin(1e-12));  // the pole: one direction

  knowledge::KnowledgeBase round = kb;  // round the circle in phi: the cells between the last and first columns too
  round.grids[0].phi_to = 348 * kDegree;
  round.grids[0].phi_step = 12 * kDegree;
  round.grids[0].theta_to = 24 * kDegree;
  round.grids[0].theta_step = 12 * kDegree;
  round.views.clear();
  for (const auto& label : knowledge::grid_views(round.grids[0])) round.views.push_back({round.views.size(), label, {}, {}});
  const auto around = views_between_training_views(round);
  REQUIRE(around.size() == 2 * 30);
  CHECK(around[29].phi == Approx(354 * kDegree));
  knowledge::KnowledgeBase one_row = kb;  // a single row in theta has no cell
  one_row.grids[0].theta_to = 0;
  CHECK(views_between_training_views(one_row).empty());
  // A candidate another grid trains is left out.
  knowledge::KnowledgeBase overlap = kb;
  overlap.views.push_back({overlap.views.size(), {5 * kDegree, 5 * kDegree, 0, 0.4}, {}, {}});
  CHECK(views_between_training_views(overlap).size() == 3);
}

TEST_CASE("find_optimal_view with scripted errors chooses the known candidate and trains the 2D algorithm there") {
  const fs::path dir = test::scratch_folder("pose/scripted_optimal_view");
  const fs::path base = scripted_base(dir / "base", {"scripted_a", "scripted_b", "scripted_2d"});
  const knowledge::KnowledgeBase kb = knowledge::read_knowledge_base(base);
  const std::vector<knowledge::ViewLabel> candidates = views_between_training_views(kb);
  REQUIRE(candidates.size() == 4);
  // Test image k is filled with grey level k; each candidate has five, its own first.
  // a: candidate 1's own image is the best single one (0.1 deg), its
  // neighbourhood poor (4 deg); candidate 2 is 0.5 deg all round. b: its best,
  // candidate 0, 1 deg. Overall: a's candidate 2, by the mean over five images.
  std::vector<double> a(20, 3 * kDegree), b(20, 6 * kDegree), none(20, 0.0);
  a[5] = 0.1 * kDegree;
  for (int k = 6; k < 10; ++k) a[k] = 4 * kDegree;
  for (int k = 10; k < 15; ++k) a[k] = 0.5 * kDegree;
  for (int k = 0; k < 5; ++k) b[k] = 1 * kDegree;
  std::vector<Pose> truths;  // cMo of each test image, as rendered
  knowledge::EstimatorCatalog catalog;
  catalog.add("scripted_a", [&](const std::string&) { return std::make_unique<ScriptedEstimator>("scripted_a", false, &truths, a); });
  catalog.add("scripted_b", [&](const std::string&) { return std::make_unique<ScriptedEstimator>("scripted_b", false, &truths, b); });
  catalog.add("scripted_2d", [&](const std::string&) { return std::make_unique<ScriptedEstimator>("scripted_2d", true, &truths, none); });
  OptimalViewSearch search;
  search.render = [&](const std::vector<Pose>& wMc) {
    std::vector<cv::Mat> images;
    truths.clear();
    for (std::size_t k = 0; k < wMc.size(); ++k) {
      truths.push_back(wMc[k].inverse() * kb.wMo);
      images.push_back(cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(double(k))));
    }
    return images;
  };
  const OptimalViews chosen = find_optimal_view(base, catalog, search);
  REQUIRE(truths.size() == 20);
  for (std::size_t c = 0; c < 4; ++c) {
    const Pose own = (kb.wMo * knowledge::half_sphere_view(candidates[c])).inverse() * kb.wMo;
    CHECK(rotation_distance(truths[5 * c], own) < 1e-12);
    for (std::size_t k = 5 * c + 1; k < 5 * c + 5; ++k) {  // the neighbourhood: 2.5 deg off, still no training view
      CHECK(rotation_distance(truths[k], own) == Approx(2.5 * kDegree).epsilon(0.05));
      const Pose wMc = kb.wMo * truths[k].inverse();
      double nearest = M_PI;
      for (const auto& v : kb.views) nearest = std::min(nearest, rotation_distance(wMc, v.wMc));
      CHECK(nearest > 2 * kDegree);
    }
  }
  CHECK(chosen.per_estimator.size() == 2);  // the in-plane one is no candidate
  CHECK(chosen.per_estimator.at("scripted_a").view == 2);
  CHECK(chosen.per_estimator.at("scripted_a").error == Approx(0.5 * kDegree));
  CHECK(chosen.per_estimator.at("scripted_b").view == 0);
  CHECK(chosen.overall.estimator == "scripted_a");
  CHECK(chosen.overall.view == 2);
  CHECK(chosen.overall.label.theta == Approx(15 * kDegree));
  CHECK(chosen.overall.label.phi == Approx(5 * kDegree));

  // Recorded with its own render, half a step off the grid.
  const knowledge::KnowledgeBase after = knowledge::read_knowledge_base(base);
  REQUIRE(after.optimal_view);
  CHECK(after.optimal_view->label.theta == Approx(15 * kDegree));
  CHECK(after.optimal_view->label.phi == Approx(5 * kDegree));
  CHECK(after.optimal_view->label.distance == Approx(0.4));
  double nearest = M_PI;
  for (const auto& v : after.views) nearest = std::min(nearest, view_direction_angle(after.optimal_view->label, v.label));
  CHECK(nearest >= 5 * kDegree - 1e-9);
  CHECK(nearest <= 5.5 * kDegree);
  const cv::Mat image = cv::imread((base / after.optimal_view->image).string());
  REQUIRE(!image.empty());
  CHECK(image.at<cv::Vec3b>(0, 0)[0] == 10);
  CHECK(translation_distance(after.optimal_wMc(), after.wMo * knowledge::half_sphere_view(candidates[2])) < 1e-12);

  // The in-plane estimator learnt the render at the optimal view, not a training view.
  const auto two_d = knowledge::load_estimator(base, "scripted_2d", catalog);
  const auto& scripted = dynamic_cast<const ScriptedEstimator&>(*two_d);
  CHECK(scripted.grey_ == 10);
  CHECK(scripted.label_.theta == Approx(15 * kDegree));
  CHECK(scripted.label_.phi == Approx(5 * kDegree));
  CHECK(scripted.id_ == after.views.size());
  // A 3D estimator retrained does not learn it.
  knowledge::retrain_estimators(base, {"scripted_a"}, catalog);
  CHECK(dynamic_cast<const ScriptedEstimator&>(*knowledge::load_estimator(base, "scripted_a", catalog)).grey_ == -1);

  // One image a candidate: the lottery's winner, candidate 1.
  search.neighbourhood = false;
  a.assign(20, 3 * kDegree);
  a[1] = 0.1 * kDegree, a[2] = 0.5 * kDegree;
  const OptimalViews single = find_optimal_view(base, catalog, search);
  CHECK(truths.size() == 4);
  CHECK(single.overall.view == 1);
  CHECK(knowledge::read_knowledge_base(base).optimal_view->label.phi == Approx(15 * kDegree));
}

TEST_CASE("find_optimal_view refuses a base without views between its training views") {
  const fs::path dir = test::scratch_folder("pose/no_candidates");
  const fs::path base = scripted_base(dir / "base", {"scripted_a"});
  knowledge::KnowledgeBase kb = knowledge::read_knowledge_base(base);
  kb.grids[0].theta_to = 0;
  knowledge::write_knowledge_files(base, kb);
  knowledge::EstimatorCatalog catalog;
  catalog.add("scripted_a", [](const std::string&) {
    static const std::vector<Pose> none;
    return std::make_unique<ScriptedEstimator>("scripted_a", false, &none, std::vector<double>{});
  });
  CHECK_THROWS_WITH(find_optimal_view(base, catalog), Catch::Contains("no view between its training views"));
}

TEST_CASE("the optimal view is recorded in knowledge.yaml with its render; a view off the half-sphere is refused") {
  const fs::path dir = test::scratch_folder("pose/optimal_view");
  const fs::path base = dir / "power_socket";
  fs::copy(fs::path(VISATEC_SOURCE_DIR) / "tests/graphs/valid/data/knowledge/power_socket", base,
           fs::copy_options::recursive);
  CHECK(!knowledge::read_knowledge_base(base).optimal_view);
  const knowledge::ViewLabel view{5 * kDegree, 5 * kDegree, 0.1, 0.4};
  const cv::Mat image(30, 40, CV_8UC3, cv::Scalar(10, 20, 30));
  knowledge::record_optimal_view(base, view, image);
  const auto recorded = knowledge::read_knowledge_base(base).optimal_view;
  REQUIRE(recorded);
  CHECK(recorded->label.theta == view.theta);  // 17 digits: exact
  CHECK(recorded->label.phi == view.phi);
  CHECK(recorded->label.roll == view.roll);
  CHECK(recorded->label.distance == view.distance);
  CHECK(recorded->image == "optimal_view.png");
  CHECK(cv::norm(cv::imread((base / "optimal_view.png").string()), image, cv::NORM_INF) == 0);
  CHECK(test::read_file(base / "knowledge.yaml").find("optimal_view: {theta: ") != std::string::npos);
  const std::string manifest = test::read_file(base / "knowledge.yaml");
  CHECK_THROWS_WITH(knowledge::record_optimal_view(base, {2.0, 0, 0, 0.4}, image), Catch::Contains("upper half-sphere"));
  CHECK_THROWS_WITH(knowledge::record_optimal_view(base, {0.1, 0, 0, -1}, image), Catch::Contains("upper half-sphere"));
  CHECK_THROWS_WITH(knowledge::record_optimal_view(base, view, cv::Mat()), Catch::Contains("render is empty"));
  CHECK(test::read_file(base / "knowledge.yaml") == manifest);
  CHECK_THROWS_AS(knowledge::record_optimal_view(dir / "missing", view, image), knowledge::KnowledgeError);
}

TEST_CASE("find_optimal_view renders a test view between the training views and records the best") {
  const fs::path dir = test::scratch_folder("pose/find_optimal_view");
  const fs::path base = dir / "power_socket";
  fs::copy(fs::path(VISATEC_SOURCE_DIR) / "tests/graphs/valid/data/knowledge/power_socket", base,
           fs::copy_options::recursive);
  {  // the copy's scene, relative to the base, must lead to the checkout's again
    knowledge::KnowledgeBase copied = knowledge::read_knowledge_base(base);
    copied.render.scene = fs::path(VISATEC_SOURCE_DIR) / "sim/scenes/workplace.pov";
    knowledge::write_knowledge_files(base, copied);
  }
  std::size_t renders = 0;
  OptimalViewSearch search;
  search.progress = [&renders](std::size_t done, std::size_t) { renders = done; };
  const OptimalViews chosen = find_optimal_view(base, pose_estimators(), search);
  const knowledge::KnowledgeBase after = knowledge::read_knowledge_base(base);
  CHECK(renders == 5);  // a 2 x 2 grid: one cell, with its neighbourhood
  REQUIRE(after.optimal_view);
  CHECK(after.optimal_view->label.theta == Approx(5 * kDegree));
  CHECK(after.optimal_view->label.phi == Approx(5 * kDegree));
  CHECK(chosen.overall.view == 0);
  CHECK(chosen.per_estimator.count("two_d") == 0);  // in-plane only: no candidate
  CHECK(chosen.per_estimator.count("ncc_nearest_view") == 1);
  // The choice has the lowest mean error of its estimator.
  CHECK(chosen.overall.error <= chosen.per_estimator.at(chosen.overall.estimator).error);
  // The in-plane estimator was trained again, on the render at the optimal view.
  const auto two_d = knowledge::load_estimator(base, "two_d", pose_estimators());
  CHECK(two_d->trained_views() == 1);
  const auto& trained = dynamic_cast<const TwoDEstimator&>(*two_d);
  CHECK(trained.trained_label().theta == Approx(5 * kDegree));
  CHECK(trained.trained_label().phi == Approx(5 * kDegree));
  CHECK(trained.trained_view_id() == after.views.size());
  CHECK_THROWS_WITH(knowledge::retrain_estimators(base, {"magic"}, pose_estimators()),
                    Catch::Contains("no database of estimator 'magic'"));
  CHECK_THROWS_AS(find_optimal_view(dir / "missing", pose_estimators()), knowledge::KnowledgeError);
}
