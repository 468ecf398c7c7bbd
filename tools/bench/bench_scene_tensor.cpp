// Scene tensor S22 (seed 2.1.3): the separable correlator against the direct sum of
// eq. 2.12 and against cv::cornerHarris, on one 640x480 image, in one run.
//
// Goals: the separable pipeline >= 20x faster than the direct form, and <= 10x the
// time of cornerHarris. The direct form runs on an 80x60 crop (1/64 of the frame)
// and is scaled per pixel to the full frame (counter `frame_ms`); the ratios are
// measured inside one benchmark (BM_SceneTensorRatios), interleaved so they share the
// machine state, as thread CPU time (wall time swings with the machine's load).
// Single-threaded (cv::setNumThreads(1)) for a like-for-like comparison.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "visatec/features/orientation_tensor.hpp"
#include "visatec/features/scene_tensor.hpp"

namespace {

using visatec::features::SceneTensorMoments;
using visatec::features::SceneTensorWindow;

// Random anti-aliased polygons and mild noise, deterministic.
const cv::Mat& bench_image() {
  static const cv::Mat image = [] {
    cv::RNG rng(20260);
    cv::Mat out(480, 640, CV_8U, cv::Scalar(90));
    for (int n = 0; n < 60; ++n) {
      std::vector<cv::Point> polygon;
      const cv::Point centre(rng.uniform(0, 640), rng.uniform(0, 480));
      const int corners = rng.uniform(3, 6), size = rng.uniform(15, 70);
      for (int k = 0; k < corners; ++k) {
        const double angle = 2 * CV_PI * (k + rng.uniform(0.0, 0.6)) / corners;
        polygon.push_back(centre + cv::Point(int(size * std::cos(angle)), int(size * std::sin(angle))));
      }
      cv::fillPoly(out, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(rng.uniform(20, 235)), cv::LINE_AA);
    }
    cv::Mat noise(out.size(), CV_16S);
    rng.fill(noise, cv::RNG::NORMAL, 0, 2);
    cv::Mat noisy;
    cv::add(out, noise, noisy, cv::noArray(), CV_8U);
    return noisy;
  }();
  return image;
}

// Seconds of CPU time of this thread.
double thread_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

const cv::Rect kCrop(280, 210, 80, 60);
constexpr double kCropScale = (640.0 * 480.0) / (80.0 * 60.0);

double harris_once() {
  cv::Mat response;
  const double start = thread_seconds();
  cv::cornerHarris(bench_image(), response, 2, 3, 0.04);
  benchmark::DoNotOptimize(response.data);
  return thread_seconds() - start;
}

// S22 by eq. 2.12 at every pixel of the crop (of the full frame's tensor field).
double direct_crop_once(const cv::Mat& tensor) {
  const SceneTensorWindow window;
  const double start = thread_seconds();
  double sum = 0.0;
  for (int y = kCrop.y; y < kCrop.y + kCrop.height; ++y)
    for (int x = kCrop.x; x < kCrop.x + kCrop.width; ++x)
      sum += visatec::features::scene_tensor_direct(tensor, {x, y}, window)(4, 4);
  benchmark::DoNotOptimize(sum);
  return thread_seconds() - start;
}

void BM_SceneTensorHarrisBaseline(benchmark::State& state) {
  cv::setNumThreads(1);
  for (auto _ : state) harris_once();
}
BENCHMARK(BM_SceneTensorHarrisBaseline)->Unit(benchmark::kMillisecond);

// The full pipeline: orientation tensor, 47 correlations, rank measure, peaks, lines,
// with the detector's buffers kept between frames (as the node keeps them), on the
// default grid of step 2 and with every pixel analysed (grid_step 1).
void BM_SceneTensor2D(benchmark::State& state) {
  cv::setNumThreads(1);
  visatec::features::SceneTensorOptions params;
  params.grid_step = int(state.range(0));
  visatec::features::SceneTensorDetector detector(params);
  std::size_t count = 0;
  for (auto _ : state) count = detector.detect(bench_image()).size();
  state.counters["features"] = double(count);
}
BENCHMARK(BM_SceneTensor2D)->ArgName("grid_step")->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond);

// The same through the free function, which allocates its buffers on every call.
void BM_SceneTensor2DFreeFunction(benchmark::State& state) {
  cv::setNumThreads(1);
  for (auto _ : state) benchmark::DoNotOptimize(visatec::features::detect_scene_tensor_features(bench_image()).size());
}
BENCHMARK(BM_SceneTensor2DFreeFunction)->Unit(benchmark::kMillisecond);

// The same with OpenCV's thread pool (the row strips run in
// parallel, and a strip's three channels); for information, not a goal.
void BM_SceneTensor2DThreaded(benchmark::State& state) {
  cv::setNumThreads(-1);
  for (auto _ : state) benchmark::DoNotOptimize(visatec::features::detect_scene_tensor_features(bench_image()).size());
  cv::setNumThreads(1);
}
BENCHMARK(BM_SceneTensor2DThreaded)->Unit(benchmark::kMillisecond)->UseRealTime();

// The separable correlator alone: 47 1D correlations into the 37 moment images of
// the whole frame (45 MB, the buffer kept between iterations), and on the grid of
// step 2 that the detection uses.
void BM_SceneTensorMoments(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat tensor = visatec::features::orientation_tensor(bench_image(), {1.0, 0.0});
  std::array<cv::Mat, 3> planes;
  cv::split(tensor, planes.data());
  SceneTensorMoments moments(SceneTensorWindow{});
  const int step = int(state.range(0));
  for (auto _ : state) {
    moments.compute(planes, cv::Rect(0, 0, tensor.cols, tensor.rows), step);
    benchmark::DoNotOptimize(moments.image(0).data);
  }
}
BENCHMARK(BM_SceneTensorMoments)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// S22 only, direct (eq. 2.12) on the crop; frame_ms scales it to 640x480.
void BM_SceneTensorDirectS22(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat tensor = visatec::features::orientation_tensor(bench_image(), {1.0, 0.0});
  double total = 0.0;
  for (auto _ : state) total += direct_crop_once(tensor);
  state.counters["frame_ms"] = 1e3 * kCropScale * total / double(state.iterations());
}
BENCHMARK(BM_SceneTensorDirectS22)->Unit(benchmark::kMillisecond);

// The goals as ratios, measured in the same run, interleaved so that both sides see
// the same machine state: per round five cornerHarris calls and one scene-tensor
// detection (each as a stream would call it: cornerHarris into a fresh output, the
// detector keeping its buffers, as the node does), every fifth round the direct form.
// Ratios of medians; on a virtual machine one call in a few can take several times
// its usual time (page faults of fresh allocations), which medians ignore.
void BM_SceneTensorRatios(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat tensor = visatec::features::orientation_tensor(bench_image(), {1.0, 0.0});
  visatec::features::SceneTensorDetector detector;
  auto detect_once = [&] {
    const double start = thread_seconds();
    benchmark::DoNotOptimize(detector.detect(bench_image()).size());
    return thread_seconds() - start;
  };
  std::vector<double> harris, separable, direct;
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  for (int warm = 0; warm < 3; ++warm) harris_once(), detect_once();
  for (auto _ : state) {
    for (int round = 0; round < 20; ++round) {
      for (int k = 0; k < 5; ++k) harris.push_back(harris_once());
      separable.push_back(detect_once());
      if (round % 5 == 0) direct.push_back(kCropScale * direct_crop_once(tensor));
    }
  }
  const double h = median(harris), s = median(separable), d = median(direct);
  state.counters["harris_ms"] = 1e3 * h;
  state.counters["scene_tensor_ms"] = 1e3 * s;
  state.counters["direct_frame_ms"] = 1e3 * d;
  state.counters["scene_tensor_over_harris"] = s / h;  // goal <= 10
  state.counters["direct_over_scene_tensor"] = d / s;  // goal >= 20
}
BENCHMARK(BM_SceneTensorRatios)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
