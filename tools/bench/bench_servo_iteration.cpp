// One servo iteration of the demonstrator, the render excluded (issue 11: all
// estimators plus multi-cue at most 100 ms on 2 cores), at its operating point:
// the power socket of pipelines/demonstrator.yaml (x 0.08, y -0.05, yaw 0.4
// rad) seen at 320x240 from the knowledge base's optimal view, after the
// survey's 6 views on a ring 25 deg around it, so that silhouette.Pose fits 7
// views at once as in the loop and fusion.MultiCue has 5 views of history.
//
// The knowledge base is the one the demonstrator trains
// (`visatec run pipelines/demonstrator.yaml` writes build/knowledge/power_socket;
// VISATEC_BENCH_KNOWLEDGE names another folder); without it these benchmarks
// stop with an error saying so. The 7 views are rendered once with POV-Ray.
//
// BM_ServoIteration runs the iteration as the graph's 2 worker threads do
// (the tensor estimator beside log-polar then 2D, then multi-cue, then the
// silhouette refinement), wall and process CPU time; the BM_ServoIteration*
// parts run each stage alone on one thread (its thread CPU time), the
// silhouette refinement also without its parallel loops, as the baseline of
// its speed-up in the same run.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>

#include <Eigen/Geometry>
#include <opencv2/core/utility.hpp>
#include <tbb/global_control.h>
#include <tbb/parallel_invoke.h>

#include "visatec/fusion/multi_cue.hpp"
#include "visatec/fusion/pose_history.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/render_views.hpp"
#include "visatec/knowledge/training.hpp"
#include "visatec/knowledge/view_grid.hpp"
#include "visatec/pose/pose_estimators.hpp"
#include "visatec/silhouette/silhouette_pose.hpp"
#include "visatec/silhouette/surface_model.hpp"

namespace {

using namespace visatec;
constexpr double kDegree = M_PI / 180.0;

std::filesystem::path knowledge_folder() {
  if (const char* given = std::getenv("VISATEC_BENCH_KNOWLEDGE")) return given;
  return std::filesystem::path(VISATEC_SOURCE_DIR) / "build" / "knowledge" / "power_socket";
}

// pipelines/demonstrator.yaml's silhouette.Pose: hypotheses 2, history_views 8,
// of which 7 at the optimal view: the ring's 6 and the current view, which
// replaces the ring's centre (within history_spacing_deg of it).
constexpr std::size_t kRefinedHypotheses = 2;
constexpr std::size_t kSilhouetteViews = 7;

struct IterationCase {
  std::string missing;  // why the case could not be made; "" when it could
  Pose wMo;             // the true object
  CameraModel camera;   // the current view (the optimal one), wMc set
  cv::Mat image;
  std::unique_ptr<knowledge::TrainableEstimator> tensor, log_polar, two_d;
  std::optional<silhouette::SurfaceModel> model;
  silhouette::SilhouettePoseOptions single, joint;  // silhouette.Pose's, as its open() makes them
  double history_min_fit = 0.9;                     // silhouette.Pose's default
  std::vector<silhouette::OutlineView> kept_views;  // the ring's views, oldest first
  fusion::PoseHistory fusion_history{{0.7, 5}};     // the last 4 ring views' estimates
  std::int64_t step = 0;                            // the current view's
};

struct IterationResult {
  ObjectHypotheses tensor, log_polar, two_d, fused, refined;
};

ObjectHypotheses fuse(const IterationCase& c, const IterationResult& r) {
  fusion::PoseHistory history = c.fusion_history;
  history.add(c.step, c.camera, fusion::with_in_plane({r.tensor, r.log_polar}, &r.two_d, c.camera));
  return fusion::integrate_cues(history.cues(), c.camera, {}, history.current_weight());
}

// silhouette.Pose's process(): the best fused hypotheses refined on this
// view, then fitted over the kept views and this one (refit_over_views).
ObjectHypotheses refine(const IterationCase& c, const ObjectHypotheses& fused) {
  std::vector<Pose> starts;
  for (const auto& h : fused.ranked)
    if (starts.size() < kRefinedHypotheses) starts.push_back(h.cMo);
  silhouette::ImageOutline outline = silhouette::image_outline(c.image, c.camera, c.single.threshold, c.single.channel);
  ObjectHypotheses out;
  for (const auto& fit : silhouette::estimate_poses(outline, c.camera, *c.model, starts, c.single)) {
    ObjectHypothesis h;
    h.cMo = fit.cMo;
    h.confidence = fit.fit;
    out.ranked.push_back(h);
  }
  out.rank();
  if (out.ranked.empty()) return out;
  std::vector<silhouette::OutlineView> views = c.kept_views;
  views.push_back({std::move(outline), c.camera});
  std::vector<silhouette::SilhouettePoseResult> single;
  for (const auto& h : out.ranked) single.push_back({h.cMo, h.confidence});
  out.ranked.clear();
  for (const auto& fit : silhouette::refit_over_views(views, *c.model, single, c.history_min_fit, c.joint)) {
    ObjectHypothesis h;
    h.cMo = c.camera.wMc->inverse() * fit.wMo;
    h.confidence = fit.fit;
    out.ranked.push_back(h);
  }
  out.rank();
  return out;
}

IterationResult iterate(const IterationCase& c) {
  IterationResult r;
  tbb::parallel_invoke([&] { r.tensor = c.tensor->estimate(c.image, c.camera, 5); },
                       [&] {
                         r.log_polar = c.log_polar->estimate(c.image, c.camera, 5);
                         r.two_d = c.two_d->estimate(c.image, c.camera, 5);
                       });
  r.fused = fuse(c, r);
  r.refined = refine(c, r.fused);
  return r;
}

IterationCase make_case() {
  IterationCase c;
  const std::filesystem::path folder = knowledge_folder();
  if (!std::filesystem::exists(knowledge::manifest_file(folder))) {
    c.missing = "no knowledge base at " + folder.string() +
                ": run `visatec run pipelines/demonstrator.yaml` first, or set VISATEC_BENCH_KNOWLEDGE";
    return c;
  }
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(folder);
  if (!base.optimal_view) {
    c.missing = "the knowledge base at " + folder.string() + " has no optimal view";
    return c;
  }
  c.tensor = knowledge::load_estimator(folder, "tensor", pose::pose_estimators());
  c.log_polar = knowledge::load_estimator(folder, "log_polar", pose::pose_estimators());
  c.two_d = knowledge::load_estimator(folder, "two_d", pose::pose_estimators());

  // The demonstrator's object and camera (camera.Sim: 320x240, fov 40 deg,
  // antialias 0), its optimal view and the survey's ring (supervisor.cpp).
  c.wMo = Pose::from_array({0.08, -0.05, 0, 0, 0, 0.4}) * base.wMo;
  const Pose optimal = c.wMo * knowledge::half_sphere_view(base.optimal_view->label);
  std::vector<Pose> wMc;
  const Eigen::Matrix3d r = optimal.rotation_matrix();
  for (int k = 0; k < 6; ++k) {
    const double around = 2.0 * M_PI * k / 6.0;
    const Eigen::Vector3d axis = std::cos(around) * r.col(0) + std::sin(around) * r.col(1);
    Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
    turn.linear() = Eigen::AngleAxisd(25.0 * kDegree, axis).toRotationMatrix();
    turn.translation() = c.wMo.translation - turn.linear() * c.wMo.translation;
    wMc.push_back(Pose::from_isometry(turn * optimal.to_isometry()));
  }
  wMc.push_back(optimal);
  const CameraModel intrinsics = CameraModel::from_fov(320, 240, 40.0 * kDegree);
  sim::RenderOptions render;
  render.antialias_depth = 0;
  render.declarations = {{"Object", 1}, {"ObjectX", 0.08}, {"ObjectY", -0.05}, {"ObjectYaw", 0.4}};
  const std::vector<cv::Mat> images = knowledge::render_training_views(
      std::filesystem::path(VISATEC_SIM_SCENES_DIR) / "workplace.pov", intrinsics, wMc, render);

  c.model.emplace(silhouette::SurfaceModel::of_object("power_socket", {5, 10, 20, 144}));
  c.single.levels = {5, 10, 20, 144};
  c.joint = c.single;
  c.joint.levels = {144};
  // The ring's views as the loop leaves them: each one's outline kept for the
  // silhouette's fit over views, the last 4 one's estimates in the fusion's
  // history, one step apart.
  for (std::size_t v = 0; v < wMc.size(); ++v) {
    CameraModel camera = intrinsics;
    camera.wMc = wMc[v];
    if (v + 1 == wMc.size()) {
      c.camera = camera;
      c.image = images[v];
      c.step = std::int64_t(v);
      break;
    }
    c.kept_views.push_back({silhouette::image_outline(images[v], camera), camera});
    if (v >= 2) {
      const ObjectHypotheses in_plane = c.two_d->estimate(images[v], camera, 5);
      c.fusion_history.add(std::int64_t(v), camera,
                           fusion::with_in_plane({c.tensor->estimate(images[v], camera, 5),
                                                  c.log_polar->estimate(images[v], camera, 5)},
                                                 &in_plane, camera));
    }
  }
  while (c.kept_views.size() > kSilhouetteViews - 1) c.kept_views.erase(c.kept_views.begin());
  return c;
}

const IterationCase& iteration_case() {
  static const IterationCase c = make_case();
  return c;
}

// The case, or false after telling the benchmark why not.
bool ready(benchmark::State& state) {
  if (iteration_case().missing.empty()) return true;
  state.SkipWithError(iteration_case().missing.c_str());
  return false;
}

// The refined pose's errors against the true object (the case is near the
// optimal view: a few tenths of a degree, as the demonstrator's last iterations).
void count_errors(benchmark::State& state, const IterationCase& c, const ObjectHypotheses& refined) {
  if (refined.ranked.empty()) return;
  const Pose wMo = *c.camera.wMc * refined.ranked.front().cMo;
  state.counters["angular_error_deg"] = rotation_distance(wMo, c.wMo) / kDegree;
  state.counters["position_error_mm"] = translation_distance(wMo, c.wMo) * 1000.0;
}

// The whole iteration on 2 threads (the graph's), OpenCV's own threads as in the run.
void BM_ServoIteration(benchmark::State& state) {
  if (!ready(state)) return;
  const IterationCase& c = iteration_case();
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  IterationResult r;
  for (auto _ : state) r = iterate(c);
  count_errors(state, c, r.refined);
}
BENCHMARK(BM_ServoIteration)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// OpenCV and TBB on one thread while a part runs.
struct OneThread {
  int before = cv::getNumThreads();
  tbb::global_control tbb_threads{tbb::global_control::max_allowed_parallelism, 1};
  OneThread() { cv::setNumThreads(1); }
  ~OneThread() { cv::setNumThreads(before); }
};

void BM_ServoIterationTensor(benchmark::State& state) {
  if (!ready(state)) return;
  const IterationCase& c = iteration_case();
  OneThread one;
  for (auto _ : state) benchmark::DoNotOptimize(c.tensor->estimate(c.image, c.camera, 5));
}
void BM_ServoIterationLogPolar(benchmark::State& state) {
  if (!ready(state)) return;
  const IterationCase& c = iteration_case();
  OneThread one;
  for (auto _ : state) benchmark::DoNotOptimize(c.log_polar->estimate(c.image, c.camera, 5));
}
void BM_ServoIterationTwoD(benchmark::State& state) {
  if (!ready(state)) return;
  const IterationCase& c = iteration_case();
  OneThread one;
  for (auto _ : state) benchmark::DoNotOptimize(c.two_d->estimate(c.image, c.camera, 5));
}
IterationResult estimates(const IterationCase& c) {
  IterationResult r;
  r.tensor = c.tensor->estimate(c.image, c.camera, 5);
  r.log_polar = c.log_polar->estimate(c.image, c.camera, 5);
  r.two_d = c.two_d->estimate(c.image, c.camera, 5);
  return r;
}
void BM_ServoIterationMultiCue(benchmark::State& state) {
  if (!ready(state)) return;
  const IterationCase& c = iteration_case();
  OneThread one;
  const IterationResult r = estimates(c);
  for (auto _ : state) benchmark::DoNotOptimize(fuse(c, r));
}
// The silhouette refinement: on one thread, and on 2 (its parallel loops).
void BM_ServoIterationSilhouette(benchmark::State& state) {
  if (!ready(state)) return;
  const IterationCase& c = iteration_case();
  IterationResult r = estimates(c);
  r.fused = fuse(c, r);
  std::optional<OneThread> one;
  if (state.range(0) == 1) one.emplace();
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(0)));
  ObjectHypotheses refined;
  for (auto _ : state) refined = refine(c, r.fused);
  count_errors(state, c, refined);
}
BENCHMARK(BM_ServoIterationTensor)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ServoIterationLogPolar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ServoIterationTwoD)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ServoIterationMultiCue)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ServoIterationSilhouette)
    ->Arg(1)
    ->Arg(2)
    ->ArgNames({"threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace
