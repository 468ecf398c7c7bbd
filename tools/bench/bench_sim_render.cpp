// The virtual camera: a set of views rendered in ONE povray process (animation
// frames over a pose table) against one povray process per view. Wall-clock
// time (UseRealTime): the work happens in child processes. Compare
// BM_SimRenderBatch/N/W against BM_SimRenderPerView/N/W of the same arguments.
//
// The render pool (issue 9): 24 or 200 training views of the power socket at 320x240,
// one povray process per view one after another (BM_SimRenderPoolBaseline)
// against sim::render_views (BM_SimRenderPool), at antialias depths 0 and 3.
// Counters: views_per_s; cpu_s_per_view, the POV-Ray CPU time (user + system
// of the children, getrusage(RUSAGE_CHILDREN) deltas) per view; and for the
// pool wall_per_cpu_share = wall / (POV-Ray CPU / cores), goal <= 1.2 (1.0:
// every core busy with POV-Ray all the time). On a machine shared with other
// work that ratio also counts the cores others took, so two more counters
// say how much was there: core_share, the CPU a busy thread per core got
// just before and after the run (1: the cores were ours), and machine_idle,
// the cores' idle fraction during the run (/proc/stat); and
// wall_per_available_cpu = wall_per_cpu_share x core_share.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <time.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include <chrono>
#include <iterator>

#include "visatec/sim/persistent_renderer.hpp"
#include "visatec/sim/render.hpp"
#include "visatec/sim/render_pool.hpp"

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

namespace {

// Training views of 6.1.2: the upper half-sphere around the power socket at
// 0.35 m. 24 views: theta 10-40 deg, phi every 60 deg (4 x 6). 200 views, the
// size of a training run (seed 6.4.4): theta 5-40 deg in 5 deg steps, phi
// 0-180 deg in 7.5 deg steps (8 x 25).
std::vector<visatec::Pose> socket_training_views(int count) {
  const bool training_run = count == 200;
  if (!training_run && count != 24) throw std::invalid_argument("socket_training_views: 24 or 200 views");
  const int rings = training_run ? 8 : 4, per_ring = training_run ? 25 : 6;
  const double theta_step = training_run ? 5.0 : 10.0, phi_step = training_run ? 7.5 : 60.0;
  std::vector<visatec::Pose> poses;
  for (int t = 1; t <= rings; ++t)
    for (int p = 0; p < per_ring; ++p) {
      const double theta = theta_step * t * M_PI / 180.0, phi = phi_step * p * M_PI / 180.0;
      const Eigen::Vector3d target(0, 0, 0.017);
      const Eigen::Vector3d eye =
          target + 0.35 * Eigen::Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      // Camera z towards the target, x along the phi circle (no roll).
      const Eigen::Vector3d z = (target - eye).normalized();
      const Eigen::Vector3d x = Eigen::Vector3d(-std::sin(phi), std::cos(phi), 0).normalized();
      Eigen::Isometry3d wMc = Eigen::Isometry3d::Identity();
      wMc.linear().col(0) = x;
      wMc.linear().col(1) = z.cross(x);
      wMc.linear().col(2) = z;
      wMc.translation() = eye;
      poses.push_back(visatec::Pose::from_isometry(wMc));
    }
  return poses;
}

visatec::sim::RenderOptions socket_options(int antialias_depth) {
  visatec::sim::RenderOptions o;
  o.antialias_depth = antialias_depth;
  o.declarations = {{"Background", 1}, {"Object", 1}};
  return o;
}

const visatec::CameraModel kTrainingCamera = visatec::CameraModel::from_fov(320, 240, 40.0 * M_PI / 180.0);

double children_cpu_seconds() {
  struct rusage usage {};
  ::getrusage(RUSAGE_CHILDREN, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double cores() { return std::max(1u, std::thread::hardware_concurrency()); }

// The CPU a busy thread per core gets over `seconds`, as a fraction of all cores.
double core_share(double seconds) {
  std::vector<std::thread> threads;
  std::vector<double> cpu(std::size_t(cores()), 0.0);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (std::size_t i = 0; i < cpu.size(); ++i)
    threads.emplace_back([&, i] {
      volatile double x = 1.0;
      while (std::chrono::steady_clock::now() < end)
        for (int k = 0; k < 10000; ++k) x = x * 1.0000001 + 1e-9;
      timespec t{};
      ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
      cpu[i] = double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
    });
  for (auto& t : threads) t.join();
  double sum = 0;
  for (const double c : cpu) sum += c;
  return sum / (seconds * cores());
}

// Idle and total jiffies of all cores (/proc/stat's first line).
std::pair<double, double> machine_jiffies() {
  std::ifstream stat("/proc/stat");
  std::string line, cpu;
  std::getline(stat, line);
  std::istringstream fields(line);
  fields >> cpu;
  double value = 0, total = 0, idle = 0;
  for (int i = 0; fields >> value; ++i) {
    total += value;
    if (i == 3 || i == 4) idle += value;  // idle, iowait
  }
  return {idle, total};
}

// Measures around the timed loop: children's CPU, wall, machine idle.
class RunMeter {
 public:
  explicit RunMeter(bool with_share) : share_before_(with_share ? core_share(1.0) : 0.0), with_share_(with_share) {
    jiffies_ = machine_jiffies();
    cpu_ = children_cpu_seconds();
    start_ = std::chrono::steady_clock::now();
  }
  void report(benchmark::State& state, std::size_t views) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double cpu = children_cpu_seconds() - cpu_;
    const auto [idle, total] = machine_jiffies();
    state.counters["views_per_s"] = benchmark::Counter(double(views), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["cpu_s_per_view"] = cpu / double(state.iterations()) / double(views);
    state.counters["wall_per_cpu_share"] = wall / (cpu / cores());
    state.counters["machine_idle"] = (idle - jiffies_.first) / std::max(1.0, total - jiffies_.second);
    if (with_share_) {
      const double share = 0.5 * (share_before_ + core_share(1.0));
      state.counters["core_share"] = share;
      state.counters["wall_per_available_cpu"] = wall / (cpu / cores()) * share;
    }
  }

 private:
  double share_before_;
  bool with_share_;
  std::pair<double, double> jiffies_;
  double cpu_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// Baseline: one povray process per view, one after another, povray's own
// thread count (one per core).
void BM_SimRenderPoolBaseline(benchmark::State& state) {
  const auto poses = socket_training_views(int(state.range(1)));
  const auto options = socket_options(int(state.range(0)));
  const auto scene = workplace_scene();
  RunMeter meter(false);
  for (auto _ : state)
    for (const auto& pose : poses) benchmark::DoNotOptimize(visatec::sim::render(scene, kTrainingCamera, pose, options));
  meter.report(state, poses.size());
}

// The pool: processes (0: its default) and views per povray run (0: automatic
// shrinking batches).
void BM_SimRenderPool(benchmark::State& state) {
  const auto poses = socket_training_views(int(state.range(3)));
  visatec::sim::RenderPoolOptions options;
  options.render = socket_options(int(state.range(0)));
  options.processes = int(state.range(1));
  options.views_per_process = std::size_t(state.range(2));
  const auto scene = workplace_scene();
  RunMeter meter(true);
  for (auto _ : state) benchmark::DoNotOptimize(visatec::sim::render_views(scene, kTrainingCamera, poses, options));
  meter.report(state, poses.size());
}

}  // namespace

// {antialias depth, views}
BENCHMARK(BM_SimRenderPoolBaseline)
    ->ArgNames({"aa", "views"})
    ->Args({0, 24})
    ->Args({3, 24})
    ->Args({0, 200})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
// {antialias depth, processes, views per run, views}: the default (0, 0) and
// the choices it was picked from; 200 views is a training run's size.
BENCHMARK(BM_SimRenderPool)
    ->ArgNames({"aa", "processes", "batch", "views"})
    ->Args({0, 0, 0, 24})
    ->Args({0, 2, 1, 24})
    ->Args({0, 4, 1, 24})
    ->Args({0, 8, 1, 24})
    ->Args({0, 2, 0, 24})
    ->Args({0, 8, 0, 24})
    ->Args({0, 4, 6, 24})
    ->Args({3, 0, 0, 24})
    ->Args({3, 8, 0, 24})
    ->Args({3, 4, 1, 24})
    ->Args({0, 0, 0, 200})
    ->Args({0, 4, 0, 200})
    ->Args({0, 8, 0, 200})
    ->Args({0, 16, 0, 200})
    ->Args({0, 4, 25, 200})
    ->Args({3, 0, 0, 200})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

namespace {

// The closed loop's frame (issue 11): the demonstrator's camera.Sim view,
// 320x240, 40 deg, antialias 0 (pipelines/demonstrator.yaml), poses not known
// in advance. One povray process per frame (sim::render, the baseline) against
// sim::PersistentRenderer; the persistent process is started by one view
// before the timing (a loop pays that once). Counters: s_per_frame of each,
// speedup = baseline / persistent, persistent_cpu_s_per_frame (povray's
// user + system time per view), and idle_cpu_share, the CPU the stopped
// povray takes while the loop computes (0.3 s between two views; 1 would be
// one core spinning in the wrapper's wait loop). Second argument: the loop's
// computation between two views, ms (a sleep, not timed: the demonstrator's
// critical path without the render is about 86 ms); povray does its own
// between-frames work meanwhile. povray_cpu_s_per_frame counts that work too.
double process_cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));
  std::string field;
  double ticks = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i)
    if (i == 14 || i == 15) ticks += std::stod(field);  // utime, stime
  return ticks / double(::sysconf(_SC_CLK_TCK));
}

void BM_SimLoopFrame(benchmark::State& state) {
  const auto poses = views(int(state.range(0)));
  const auto cam = visatec::CameraModel::from_fov(320, 240, 40.0 * M_PI / 180.0);
  visatec::sim::RenderOptions o;
  o.antialias_depth = 0;
  o.declarations = {{"Object", 1}, {"ObjectX", 0.02}, {"ObjectY", -0.01}, {"ObjectYaw", 0.3}};
  using Clock = std::chrono::steady_clock;
  double baseline = 0, persistent = 0, persistent_cpu = 0, idle_cpu = 0, idle_wall = 0;
  for (auto _ : state) {
    auto t0 = Clock::now();
    for (const auto& pose : poses) benchmark::DoNotOptimize(visatec::sim::render(workplace_scene(), cam, pose, o));
    baseline += std::chrono::duration<double>(Clock::now() - t0).count();
    visatec::sim::PersistentRenderer renderer(workplace_scene(), o);
    renderer.render(cam, poses.back());
    const double cpu_start = process_cpu_seconds(renderer.process_id());
    for (const auto& pose : poses) {
      std::this_thread::sleep_for(std::chrono::milliseconds(state.range(1)));  // the loop's computation
      t0 = Clock::now();
      benchmark::DoNotOptimize(renderer.render(cam, pose));
      persistent += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    persistent_cpu += process_cpu_seconds(renderer.process_id()) - cpu_start;
    const double cpu_before = process_cpu_seconds(renderer.process_id());
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    idle_cpu += process_cpu_seconds(renderer.process_id()) - cpu_before;
    idle_wall += 0.3;
  }
  const double frames = double(poses.size()) * double(state.iterations());
  state.counters["baseline_s_per_frame"] = baseline / frames;
  state.counters["persistent_s_per_frame"] = persistent / frames;
  state.counters["persistent_cpu_s_per_frame"] = persistent_cpu / frames;
  state.counters["speedup"] = baseline / persistent;
  state.counters["idle_cpu_share"] = idle_cpu / idle_wall;
}

}  // namespace

BENCHMARK(BM_SimLoopFrame)->Args({12, 0})->Args({12, 100})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
