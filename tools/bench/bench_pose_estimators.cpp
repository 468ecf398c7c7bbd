// The trainable pose estimators (tensor, log_polar, two_d) on a 320x240 frame of the power socket with a
// 200-view knowledge base (issue 10: at most 50 ms on one thread, features
// included), each beside its feature extraction alone in the same run.
//
// The 200 training views: 10 rendered half-sphere views (theta 0-40, phi
// 0-120), each also turned in the image plane in 20 steps of 18 deg, so the
// database holds as many prototypes as 200 rendered views would. The query is a
// rendered view between them (theta 15, phi 25). OpenCV runs on one thread
// (cv::setNumThreads(1)) for these benchmarks.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "visatec/features/scene_tensor.hpp"
#include "visatec/features/tensor_doublets.hpp"
#include "visatec/knowledge/render_views.hpp"
#include "visatec/knowledge/view_grid.hpp"
#include "visatec/features/point_feature_input.hpp"
#include "visatec/pose/log_polar_estimator.hpp"
#include "visatec/pose/tensor_estimator.hpp"
#include "visatec/pose/two_d_estimator.hpp"

namespace {

using namespace visatec;
constexpr double kDegree = M_PI / 180.0;

struct PoseBenchData {
  CameraModel camera = CameraModel::from_fov(320, 240, 40.0 * kDegree);
  cv::Mat query;
  std::vector<knowledge::LabelledView> training;  // 200 views
};

const PoseBenchData& data() {
  static const PoseBenchData d = [] {
    PoseBenchData out;
    std::vector<knowledge::ViewLabel> labels;
    labels.push_back({0, 0, 0, 0.4});
    for (double theta : {10.0, 20.0, 30.0})
      for (double phi : {0.0, 60.0, 120.0}) labels.push_back({theta * kDegree, phi * kDegree, 0, 0.4});
    labels.push_back({15 * kDegree, 25 * kDegree, 0, 0.4});  // the query
    std::vector<Pose> wMc;
    for (const auto& l : labels) wMc.push_back(knowledge::half_sphere_view(l));
    sim::RenderOptions render;
    render.antialias_depth = 0;
    const auto images = knowledge::render_training_views(std::filesystem::path(VISATEC_SIM_SCENES_DIR) / "workplace.pov",
                                                         out.camera, wMc, render);
    out.query = images.back();
    const cv::Point2f centre(float(out.camera.cx()), float(out.camera.cy()));
    for (int turn = 0; turn < 20; ++turn)
      for (std::size_t v = 0; v + 1 < images.size(); ++v) {
        knowledge::LabelledView view;
        view.id = out.training.size();
        cv::warpAffine(images[v], view.image, cv::getRotationMatrix2D(centre, 18.0 * turn, 1.0), images[v].size());
        view.camera = out.camera;
        view.label = labels[v];
        view.label.roll = 18.0 * turn * kDegree;
        view.cMo = wMc[v].inverse();
        out.training.push_back(std::move(view));
      }
    return out;
  }();
  return d;
}

// OpenCV on one thread while a benchmark runs.
struct OneThread {
  int before = cv::getNumThreads();
  OneThread() { cv::setNumThreads(1); }
  ~OneThread() { cv::setNumThreads(before); }
};

const pose::TensorEstimator& tensor() {
  static const std::unique_ptr<pose::TensorEstimator> estimator = [] {
    OneThread one;
    auto e = std::make_unique<pose::TensorEstimator>("power_socket");
    e->train(data().training);
    return e;
  }();
  return *estimator;
}

const pose::LogPolarEstimator& log_polar() {
  static const std::unique_ptr<pose::LogPolarEstimator> estimator = [] {
    OneThread one;
    auto e = std::make_unique<pose::LogPolarEstimator>("power_socket");
    e->train(data().training);
    return e;
  }();
  return *estimator;
}

// Trains on the view nearest theta = 0: the pole view, not turned (id 0).
const pose::TwoDEstimator& two_d() {
  static const std::unique_ptr<pose::TwoDEstimator> estimator = [] {
    OneThread one;
    auto e = std::make_unique<pose::TwoDEstimator>("power_socket");
    e->train(data().training);
    return e;
  }();
  return *estimator;
}

// Times estimator.estimate on the query view (five hypotheses); the caller
// holds OneThread.
template <class Estimator>
void time_estimates(benchmark::State& state, const Estimator& estimator) {
  for (auto _ : state) {
    const ObjectHypotheses h = estimator.estimate(data().query, data().camera, 5);
    benchmark::DoNotOptimize(h.ranked.data());
  }
}

// The tensor estimator's features alone: scene-tensor features and doublets.
void BM_TensorFeatures(benchmark::State& state) {
  const cv::Mat& query = data().query;
  OneThread one;
  const pose::TensorEstimatorOptions o;
  features::SceneTensorOptions feature_options = o.features;
  feature_options.max_keypoints = o.max_features;
  cv::Mat grey;
  std::size_t doublets = 0;
  for (auto _ : state) {
    cv::cvtColor(query, grey, cv::COLOR_BGR2GRAY);
    const auto features = features::detect_scene_tensor_features(grey, feature_options);
    doublets = features::tensor_doublets(features, o.doublets).size();
    benchmark::DoNotOptimize(doublets);
  }
  state.counters["doublets"] = double(doublets);
}
BENCHMARK(BM_TensorFeatures)->Unit(benchmark::kMillisecond);

// The whole estimate: features, KNN in the 200-view database, votes, mean-shift, five hypotheses.
void BM_TensorEstimate200Views(benchmark::State& state) {
  const pose::TensorEstimator& estimator = tensor();
  OneThread one;
  std::size_t votes = estimator.votes(data().query).size();
  time_estimates(state, estimator);
  state.counters["prototypes"] = double(estimator.prototype_count());
  state.counters["votes"] = double(votes);
  state.counters["views"] = double(estimator.trained_views());
}
BENCHMARK(BM_TensorEstimate200Views)->Unit(benchmark::kMillisecond);

// The same without the refinement between the training views (the vote mode's
// labels): the refinement's cost is the difference.
void BM_TensorEstimate200ViewsVotesOnly(benchmark::State& state) {
  static const std::unique_ptr<pose::TensorEstimator> votes_only = [] {
    auto e = std::make_unique<pose::TensorEstimator>(tensor());
    pose::TensorEstimatorOptions o = e->options();
    o.refine_views = false;
    e->set_options(o);
    return e;
  }();
  OneThread one;
  time_estimates(state, *votes_only);
}
BENCHMARK(BM_TensorEstimate200ViewsVotesOnly)->Unit(benchmark::kMillisecond);

// The whole estimate ranked by location (location_ranking.hpp: eight modes a
// hypothesis ranked, the first five refined), beside BM_TensorEstimate200Views.
void BM_TensorEstimate200ViewsByLocation(benchmark::State& state) {
  static const std::unique_ptr<pose::TensorEstimator> ranked = [] {
    auto e = std::make_unique<pose::TensorEstimator>(tensor());
    e->set_rank_by_location(true);
    return e;
  }();
  OneThread one;
  time_estimates(state, *ranked);
}
BENCHMARK(BM_TensorEstimate200ViewsByLocation)->Unit(benchmark::kMillisecond);

// The log-polar estimator's features alone: Harris points and their log-polar patches (with spectra).
void BM_LogPolarFeatures(benchmark::State& state) {
  const pose::LogPolarEstimator& estimator = log_polar();
  OneThread one;
  std::size_t patches = 0;
  for (auto _ : state) {
    patches = estimator.query_features(data().query).patches.size();
    benchmark::DoNotOptimize(patches);
  }
  state.counters["patches"] = double(patches);
}
BENCHMARK(BM_LogPolarFeatures)->Unit(benchmark::kMillisecond);

// The whole estimate: features, k nearest prototypes, circular correlations, votes, mean-shift.
void BM_LogPolarEstimate200Views(benchmark::State& state) {
  const pose::LogPolarEstimator& estimator = log_polar();
  OneThread one;
  time_estimates(state, estimator);
  state.counters["prototypes"] = double(estimator.prototypes());
  state.counters["views"] = double(estimator.trained_views());
}
BENCHMARK(BM_LogPolarEstimate200Views)->Unit(benchmark::kMillisecond);

// The same ranked by location (eight modes a hypothesis, each scale-refined).
void BM_LogPolarEstimate200ViewsByLocation(benchmark::State& state) {
  static const std::unique_ptr<pose::LogPolarEstimator> ranked = [] {
    OneThread one;
    auto e = std::make_unique<pose::LogPolarEstimator>("power_socket");
    e->train(data().training);
    e->set_rank_by_location(true);
    return e;
  }();
  OneThread one;
  time_estimates(state, *ranked);
}
BENCHMARK(BM_LogPolarEstimate200ViewsByLocation)->Unit(benchmark::kMillisecond);

// The 2D algorithm's features alone: Harris points, their Cartesian invariants and the structure multivector.
void BM_TwoDFeatures(benchmark::State& state) {
  const pose::TwoDEstimator& estimator = two_d();
  OneThread one;
  std::size_t points = 0;
  for (auto _ : state) {
    points = pose::two_d_features(features::to_grey_double(data().query, "bench"), estimator.options()).positions.size();
    benchmark::DoNotOptimize(points);
  }
  state.counters["points"] = double(points);
}
BENCHMARK(BM_TwoDFeatures)->Unit(benchmark::kMillisecond);

// The whole 2D estimate (trained on the view at the pole) on the query, and
// on the pole view turned by 18 deg, where every point matches.
void BM_TwoDEstimate(benchmark::State& state) {
  const pose::TwoDEstimator& estimator = two_d();
  OneThread one;
  const cv::Mat& image = state.range(0) == 0 ? data().query : data().training[10].image;
  for (auto _ : state) {
    const ObjectHypotheses h = estimator.estimate(image, data().camera, 5);
    benchmark::DoNotOptimize(h.ranked.data());
  }
  state.counters["trained_points"] = double(estimator.trained_points());
}
BENCHMARK(BM_TwoDEstimate)->Arg(0)->Arg(1)->ArgNames({"near_pole"})->Unit(benchmark::kMillisecond);

}  // namespace
