// Silhouette-based pose (nodes/silhouette, seed 4.4): the inverse transforms of
// a 70 x 21 surface grid (the seed's car model had 69 x 21 points) at 1, 10, 20
// and 30 phase vectors beside the seed's table 4.2 (10 to 697 ms), the direct
// sums as the seed computed them against FFTW; and one pose estimate at
// 320x240 on one thread (goal: at most 50 ms) beside its parts, the silhouette
// extraction and the image outline.
#include <benchmark/benchmark.h>

#include <cmath>

#include "visatec/silhouette/model_silhouette.hpp"
#include "visatec/silhouette/silhouette_pose.hpp"
#include "visatec/silhouette/surface_model.hpp"

namespace {

using namespace visatec;
using namespace visatec::silhouette;

const SurfaceGrid& seed_sized_grid() {
  static const SurfaceGrid grid = sample_surface(object_geometry("power_socket").parts.at(0), 70, 21);
  return grid;
}

void BM_SilhouetteInverseFourierDirect(benchmark::State& state) {
  const Eigen::ArrayXXcd spectrum = fourier_transform(seed_sized_grid().x);
  for (auto _ : state)
    for (int c = 0; c < 3; ++c) benchmark::DoNotOptimize(direct_inverse_fourier_transform(spectrum, int(state.range(0))));
}
void BM_SilhouetteInverseHartleyDirect(benchmark::State& state) {
  const Eigen::ArrayXXd spectrum = hartley_transform(seed_sized_grid().x);
  for (auto _ : state)
    for (int c = 0; c < 3; ++c) benchmark::DoNotOptimize(direct_inverse_hartley_transform(spectrum, int(state.range(0))));
}
void BM_SilhouetteInverseQuaternionDirect(benchmark::State& state) {
  const SurfaceGrid& g = seed_sized_grid();
  const QuaternionSpectrum spectrum = quaternion_fourier_transform({g.x, g.y, g.z});
  for (auto _ : state) benchmark::DoNotOptimize(direct_inverse_quaternion_fourier_transform(spectrum, int(state.range(0))));
}
void BM_SilhouetteInverseFourierFftw(benchmark::State& state) {
  const Eigen::ArrayXXcd spectrum = fourier_transform(seed_sized_grid().x);
  for (auto _ : state)
    for (int c = 0; c < 3; ++c) benchmark::DoNotOptimize(inverse_fourier_transform(spectrum, int(state.range(0))));
}
void BM_SilhouetteInverseHartleyFftw(benchmark::State& state) {
  const Eigen::ArrayXXd spectrum = hartley_transform(seed_sized_grid().x);
  for (auto _ : state)
    for (int c = 0; c < 3; ++c) benchmark::DoNotOptimize(inverse_hartley_transform(spectrum, int(state.range(0))));
}
void BM_SilhouetteInverseQuaternionFftw(benchmark::State& state) {
  const SurfaceGrid& g = seed_sized_grid();
  const QuaternionSpectrum spectrum = quaternion_fourier_transform({g.x, g.y, g.z});
  for (auto _ : state) benchmark::DoNotOptimize(inverse_quaternion_fourier_transform(spectrum, int(state.range(0))));
}
#define VISATEC_PHASE_VECTORS ->Arg(1)->Arg(10)->Arg(20)->Arg(30)->Unit(benchmark::kMillisecond)
BENCHMARK(BM_SilhouetteInverseFourierDirect) VISATEC_PHASE_VECTORS;
BENCHMARK(BM_SilhouetteInverseHartleyDirect) VISATEC_PHASE_VECTORS;
BENCHMARK(BM_SilhouetteInverseQuaternionDirect) VISATEC_PHASE_VECTORS;
BENCHMARK(BM_SilhouetteInverseFourierFftw) VISATEC_PHASE_VECTORS;
BENCHMARK(BM_SilhouetteInverseHartleyFftw) VISATEC_PHASE_VECTORS;
BENCHMARK(BM_SilhouetteInverseQuaternionFftw) VISATEC_PHASE_VECTORS;

// The socket 0.4 m in front of the camera, seen about 30 deg from above.
struct PoseCase {
  CameraModel camera = CameraModel::from_fov(320, 240, 40.0 * M_PI / 180.0);
  SurfaceModel model = SurfaceModel::of_object("power_socket", {5, 10, 20, 144});
  Pose truth = Pose::from_array({0.0, 0.0, 0.4, M_PI - 0.5, 0.0, 0.3});
  cv::Mat image = extract_silhouette(model.samples(), camera, truth).mask;
  Pose start = Pose::from_array({0.005, -0.005, 0.41, M_PI - 0.5 + 0.08, 0.05, 0.33});
};
const PoseCase& pose_case() {
  static const PoseCase c;
  return c;
}

void BM_SilhouettePoseEstimate320x240(benchmark::State& state) {
  const PoseCase& c = pose_case();
  double error = 0.0;
  for (auto _ : state) {
    const SilhouettePoseResult r = estimate_pose(c.image, c.camera, c.model, c.start);
    error = rotation_distance(r.cMo, c.truth);
    state.counters["extractions"] = r.iterations;
  }
  state.counters["rotation_error_deg"] = error * 180.0 / M_PI;
}
void BM_SilhouetteExtraction320x240(benchmark::State& state) {
  const PoseCase& c = pose_case();
  for (auto _ : state) benchmark::DoNotOptimize(extract_silhouette(c.model.level(3), c.camera, c.start));
}
void BM_SilhouetteImageOutline320x240(benchmark::State& state) {
  const PoseCase& c = pose_case();
  for (auto _ : state) benchmark::DoNotOptimize(image_outline(c.image, c.camera));
}
BENCHMARK(BM_SilhouettePoseEstimate320x240)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SilhouetteExtraction320x240)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SilhouetteImageOutline320x240)->Unit(benchmark::kMillisecond);

}  // namespace
