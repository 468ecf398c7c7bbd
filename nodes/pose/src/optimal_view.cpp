#include "visatec/pose/optimal_view.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include <Eigen/Geometry>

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

double view_direction_angle(const knowledge::ViewLabel& a, const knowledge::ViewLabel& b) {
  const Eigen::Vector3d u = knowledge::view_direction(a), w = knowledge::view_direction(b);
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

std::vector<knowledge::ViewLabel> views_between_training_views(const knowledge::KnowledgeBase& base) {
  std::vector<knowledge::ViewLabel> out;
  for (const knowledge::ViewGrid& g : base.grids) {
    if (!knowledge::check_grid(g).empty()) continue;
    const std::vector<double> thetas = knowledge::grid_steps(g.theta_from, g.theta_to, g.theta_step);
    const std::vector<double> phis = knowledge::grid_steps(g.phi_from, g.phi_to, g.phi_step);
    // Round the whole circle, the last column's cell reaches the first.
    const bool round = std::abs(phis.back() + g.phi_step - (g.phi_from + 2 * M_PI)) < 1e-6;
    const std::size_t columns = round ? phis.size() : phis.size() - 1;
    if (phis.size() < 2) continue;
    for (std::size_t t = 0; t + 1 < thetas.size(); ++t)
      for (std::size_t p = 0; p < columns; ++p) {
        const knowledge::ViewLabel v{thetas[t] + g.theta_step / 2, phis[p] + g.phi_step / 2, g.roll, g.distance};
        bool training = false;
        for (const knowledge::KnowledgeView& w : base.views)
          training = training || (view_direction_angle(v, w.label) < 1e-6 &&
                                  std::abs(v.distance - w.label.distance) < 1e-9);
        for (const knowledge::ViewLabel& w : out) training = training || knowledge::same_view(v, w);
        if (!training) out.push_back(v);
      }
  }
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
  const std::vector<knowledge::ViewLabel> candidates = views_between_training_views(base);
  if (candidates.empty())
    throw knowledge::KnowledgeError("knowledge base '" + folder.string() +
                                    "' has no view between its training views to choose the optimal view from (its "
                                    "grids need two rows in theta and two columns in phi)");
  // Each candidate's own view first, then its neighbourhood's.
  std::vector<Pose> poses;
  std::vector<TestView> tests;
  std::vector<std::size_t> own;  // the index of each candidate's own test
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    std::vector<knowledge::ViewLabel> views{candidates[i]};
    if (search.neighbourhood) {
      double nearest = M_PI;
      for (const knowledge::KnowledgeView& v : base.views)
        nearest = std::min(nearest, view_direction_angle(candidates[i], v.label));
      const double d = nearest / 2;
      for (const auto& [theta, phi] : {std::pair{d, 0.0}, {-d, 0.0}, {0.0, d}, {0.0, -d}}) {
        knowledge::ViewLabel v = candidates[i];
        v.theta = std::clamp(v.theta + theta, 0.0, M_PI / 2);
        v.phi += phi;
        views.push_back(v);
      }
    }
    own.push_back(tests.size());
    for (const knowledge::ViewLabel& v : views) {
      const Pose wMc = base.wMo * knowledge::half_sphere_view(v);
      poses.push_back(wMc);
      tests.push_back({i, cv::Mat(), wMc.inverse() * base.wMo});
    }
  }
  std::vector<cv::Mat> images;
  if (search.render) {
    images = search.render(poses);
    if (search.progress) search.progress(poses.size(), poses.size());
  } else {
    sim::RenderOptions render;
    render.povray = search.povray;
    render.declarations = base.render.declarations;
    render.antialias_depth = base.render.antialias;
    render.light_a.on = base.render.light_a;
    render.light_b.on = base.render.light_b;
    images = knowledge::render_training_views(base.render.scene, base.camera, poses, render, search.progress);
  }
  if (images.size() != tests.size())
    throw std::logic_error("find_optimal_view: the renderer gave " + std::to_string(images.size()) + " images for " +
                           std::to_string(tests.size()) + " views");
  for (std::size_t i = 0; i < tests.size(); ++i) tests[i].image = images[i];
  std::vector<const knowledge::TrainableEstimator*> pointers;
  for (const auto& e : estimators) pointers.push_back(e.get());
  OptimalViews chosen = choose_optimal_views(run_view_trials(pointers, tests, base.camera), search.criterion);
  for (auto& [name, c] : chosen.per_estimator) c.label = candidates.at(c.view);
  chosen.overall.label = candidates.at(chosen.overall.view);
  knowledge::record_optimal_view(folder, chosen.overall.label, images.at(own.at(chosen.overall.view)));
  // The in-plane estimators are trained on the optimal view (seed 6.1.2).
  if (!in_plane.empty()) knowledge::retrain_estimators(folder, in_plane, catalog);
  return chosen;
}

}  // namespace visatec::pose
