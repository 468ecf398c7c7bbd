// The virtual camera: a set of views rendered in ONE povray process (animation
// frames over a pose table) against one povray process per view. Wall-clock
// time (UseRealTime): the work happens in child processes. Compare
// BM_SimRenderBatch/N/W against BM_SimRenderPerView/N/W of the same arguments.
#include <benchmark/benchmark.h>

#include <cmath>

#include "visatec/sim/render.hpp"

namespace {

std::filesystem::path workplace_scene() { return std::filesystem::path(VISATEC_SIM_SCENES_DIR) / "workplace.pov"; }

std::vector<visatec::Pose> views(int count) {
  std::vector<visatec::Pose> poses;
  for (int i = 0; i < count; ++i) {
    // Looking down from 0.4 m, rolling about the optical axis (seed fig. 6.5).
    const double roll = 2 * M_PI * i / count;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.01 * std::cos(roll), 0.01 * std::sin(roll), 0.4);
    poses.push_back(visatec::Pose::from_isometry(T));
  }
  return poses;
}

visatec::sim::RenderOptions options() {
  visatec::sim::RenderOptions o;
  o.antialias_depth = 2;
  o.antialias_threshold = 0.05;
  o.declarations = {{"Background", 1}, {"Object", 2}, {"Clutter", 1}};
  return o;
}

visatec::CameraModel camera(const benchmark::State& state) {
  const int width = int(state.range(1));
  return visatec::CameraModel::from_fov(width, width * 3 / 4, 60.0 * M_PI / 180.0);
}

void BM_SimRenderPerView(benchmark::State& state) {
  const auto poses = views(int(state.range(0)));
  const auto cam = camera(state);
  for (auto _ : state)
    for (const auto& pose : poses) benchmark::DoNotOptimize(visatec::sim::render(workplace_scene(), cam, pose, options()));
  state.counters["views_per_s"] = benchmark::Counter(double(poses.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_SimRenderBatch(benchmark::State& state) {
  const auto poses = views(int(state.range(0)));
  const auto cam = camera(state);
  for (auto _ : state) benchmark::DoNotOptimize(visatec::sim::render_batch(workplace_scene(), cam, poses, options()));
  state.counters["views_per_s"] = benchmark::Counter(double(poses.size()), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_SimRenderPerView)->Args({16, 160})->Args({16, 320})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_SimRenderBatch)->Args({16, 160})->Args({16, 320})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
