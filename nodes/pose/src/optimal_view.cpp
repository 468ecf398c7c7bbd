#include "visatec/pose/optimal_view.hpp"

#include <cmath>
#include <stdexcept>
#include <tuple>

#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/knowledge/render_views.hpp"
#include "visatec/knowledge/training.hpp"
#include "visatec/knowledge/view_grid.hpp"
#include "visatec/pose/pose_errors.hpp"

namespace visatec::pose {

std::vector<ViewTrial> run_view_trials(const std::vector<const knowledge::TrainableEstimator*>& estimators,
                                       const std::vector<TestView>& tests, const CameraModel& camera) {
  std::vector<ViewTrial> out;
  for (const knowledge::TrainableEstimator* estimator : estimators)
    for (const TestView& test : tests) {
      const ObjectHypotheses h = estimator->estimate(test.image, camera, 1);
      ViewTrial trial{estimator->name(), test.view, 0.0, M_PI};
      if (!h.empty()) {
        trial.confidence = h.ranked.front().confidence;
        trial.error = angular_error(h.ranked.front().cMo, test.cMo);
      }
      out.push_back(trial);
    }
  return out;
}

OptimalViews choose_optimal_views(const std::vector<ViewTrial>& trials, OptimalViewCriterion criterion) {
  if (trials.empty()) throw std::invalid_argument("choose_optimal_views: no trials");
  // Means per (estimator, view).
  std::map<std::pair<std::string, std::size_t>, std::tuple<double, double, int>> sums;
  for (const ViewTrial& t : trials) {
    auto& [confidence, error, count] = sums[{t.estimator, t.view}];
    confidence += t.confidence, error += t.error, ++count;
  }
  auto better = [criterion](const OptimalViewChoice& a, const OptimalViewChoice& b) {
    if (criterion == OptimalViewCriterion::error)
      return a.error < b.error || (a.error == b.error && a.confidence > b.confidence);
    return a.confidence > b.confidence || (a.confidence == b.confidence && a.error < b.error);
  };
  OptimalViews out;
  for (const auto& [key, sum] : sums) {
    const auto& [confidence, error, count] = sum;
    const OptimalViewChoice c{key.second, key.first, confidence / count, error / count};
    auto found = out.per_estimator.find(key.first);
    // Views in ascending order: a tie keeps the lower view.
    if (found == out.per_estimator.end() || better(c, found->second)) out.per_estimator[key.first] = c;
  }
  bool first = true;
  for (const auto& [name, c] : out.per_estimator)
    if (first || better(c, out.overall)) out.overall = c, first = false;
  return out;
}

OptimalViews find_optimal_view(const std::filesystem::path& folder, const knowledge::EstimatorCatalog& catalog,
                               const OptimalViewSearch& search) {
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(folder);
  std::vector<std::unique_ptr<knowledge::TrainableEstimator>> estimators;
  std::vector<std::string> in_plane;  // trained on the optimal view once it is chosen
  for (const knowledge::TrainedEstimator& trained : base.estimators) {
    auto estimator = knowledge::load_estimator(folder, trained.name, catalog);
    if (estimator->in_plane_only()) in_plane.push_back(trained.name);
    else estimators.push_back(std::move(estimator));
  }
  if (estimators.empty())
    throw knowledge::KnowledgeError("knowledge base '" + folder.string() +
                                    "' has no trained 3D estimator to choose its optimal view with");
  std::vector<Pose> poses;
  std::vector<TestView> tests;
  for (std::size_t i = 0; i < base.views.size(); ++i) {
    knowledge::ViewLabel beside = base.views[i].label;
    beside.theta += search.offset;
    beside.phi += search.offset;
    const Pose wMc = base.wMo * knowledge::half_sphere_view(beside);
    poses.push_back(wMc);
    tests.push_back({i, cv::Mat(), wMc.inverse() * base.wMo});
  }
  sim::RenderOptions render;
  render.povray = search.povray;
  render.declarations = base.render.declarations;
  render.antialias_depth = base.render.antialias;
  render.light_a.on = base.render.light_a;
  render.light_b.on = base.render.light_b;
  const std::vector<cv::Mat> images =
      knowledge::render_training_views(base.render.scene, base.camera, poses, render, search.progress);
  for (std::size_t i = 0; i < tests.size(); ++i) tests[i].image = images[i];
  std::vector<const knowledge::TrainableEstimator*> pointers;
  for (const auto& e : estimators) pointers.push_back(e.get());
  OptimalViews chosen = choose_optimal_views(run_view_trials(pointers, tests, base.camera), search.criterion);
  record_optimal_view(folder, chosen.overall.view);
  // The in-plane estimators are trained on the optimal view (seed 6.1.2).
  if (!in_plane.empty()) knowledge::retrain_estimators(folder, in_plane, catalog);
  return chosen;
}

void record_optimal_view(const std::filesystem::path& folder, std::size_t view) {
  knowledge::KnowledgeBase base = knowledge::read_knowledge_base(folder);
  if (view >= base.views.size())
    throw knowledge::KnowledgeError("knowledge base '" + folder.string() + "' has no view " + std::to_string(view) +
                                    " (it holds " + std::to_string(base.views.size()) + ")");
  base.optimal_view = view;
  knowledge::write_knowledge_files(folder, base);
}

}  // namespace visatec::pose
