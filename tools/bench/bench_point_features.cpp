// Point features on a 640 x 480 image, each beside a baseline in the same run:
// Harris against cv::cornerHarris (same work: gradients, window, response), the
// structure multivector against Harris (one image-sized DFT and four inverse
// DFTs against separable filtering), per-keypoint descriptors per 200 points.
#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "visatec/features/cartesian_invariants.hpp"
#include "visatec/features/harris.hpp"
#include "visatec/features/log_polar_patch.hpp"
#include "visatec/features/structure_multivector.hpp"

namespace {
cv::Mat bench_image() {
  cv::Mat image(480, 640, CV_8U, cv::Scalar(40));
  cv::RNG rng(7);
  for (int i = 0; i < 80; ++i) {
    const cv::Point a(rng.uniform(0, 640), rng.uniform(0, 480));
    cv::rectangle(image, a, a + cv::Point(rng.uniform(10, 60), rng.uniform(10, 60)), cv::Scalar(rng.uniform(60, 255)),
                  cv::FILLED);
  }
  cv::GaussianBlur(image, image, {0, 0}, 1.0);
  return image;
}

const cv::Mat& image() {
  static const cv::Mat m = bench_image();
  return m;
}

visatec::Keypoints keypoints() {
  visatec::features::HarrisOptions p;
  p.max_keypoints = 200;
  return visatec::features::harris_corners(image(), p);
}
}  // namespace

static void BM_OpenCvCornerHarrisBaseline(benchmark::State& state) {
  cv::Mat grey;
  cv::Mat response;
  for (auto _ : state) {
    image().convertTo(grey, CV_32F, 1.0 / 255);  // visatec converts to [0, 1] too
    cv::cornerHarris(grey, response, 5, 3, 0.04);
    benchmark::DoNotOptimize(response.data);
  }
}
BENCHMARK(BM_OpenCvCornerHarrisBaseline)->Unit(benchmark::kMillisecond);

static void BM_HarrisResponse(benchmark::State& state) {
  visatec::features::HarrisOptions p;
  for (auto _ : state) benchmark::DoNotOptimize(visatec::features::harris_response(image(), p).data);
}
BENCHMARK(BM_HarrisResponse)->Unit(benchmark::kMillisecond);

static void BM_HarrisCorners(benchmark::State& state) {
  visatec::features::HarrisOptions p;
  p.subpixel = true;
  for (auto _ : state) benchmark::DoNotOptimize(visatec::features::harris_corners(image(), p).size());
}
BENCHMARK(BM_HarrisCorners)->Unit(benchmark::kMillisecond);

static void BM_StructureMultivectorCorners(benchmark::State& state) {
  visatec::features::StructureMultivectorOptions p;
  for (auto _ : state) benchmark::DoNotOptimize(visatec::features::structure_multivector_corners(image(), p).size());
}
BENCHMARK(BM_StructureMultivectorCorners)->Unit(benchmark::kMillisecond);

static void BM_LogPolarPatches200(benchmark::State& state) {
  const auto points = keypoints();
  visatec::features::LogPolarSampler sampler;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        sampler.sample_all(image(), points, visatec::features::LogPolarSource::Grey, 1.0).patches.size());
}
BENCHMARK(BM_LogPolarPatches200)->Unit(benchmark::kMillisecond);

static void BM_CartesianInvariants200ThreeScales(benchmark::State& state) {
  const auto points = keypoints();
  for (auto _ : state)
    benchmark::DoNotOptimize(visatec::features::cartesian_invariant_descriptors(image(), points, {1.0, 2.0, 4.0}).data);
}
BENCHMARK(BM_CartesianInvariants200ThreeScales)->Unit(benchmark::kMillisecond);
