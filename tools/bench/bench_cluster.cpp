// Mean-shift clustering (nodes/cluster) of 6-D pose votes (theta, phi, alpha, x,
// y, scale; phi and alpha periodic): the grid index against the O(n^2) brute
// force of the same library, on one thread.
//
// Votes: 20 % in 8 blobs (sigma 0.4 bandwidths), 80 % uniform clutter over the
// space (theta 0..90 deg, angles 0..360 deg, a 320x240 image, scale 0.5..2),
// bandwidths 5 deg, 5 deg, 5 deg, 6 px, 6 px, 0.05. Goal: 20k votes clustered in
// well under 50 ms; the brute force runs up to 10k votes only. BM_ClusterRatios
// measures both sides interleaved in one run, as thread CPU time, ratio of medians.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "visatec/cluster/mean_shift.hpp"

namespace {

using visatec::cluster::Dimension;
using visatec::cluster::Kernel;
using visatec::cluster::MeanShift;
using visatec::cluster::MeanShiftOptions;
using visatec::cluster::Search;

constexpr double kPi = 3.141592653589793;
constexpr double kDegree = kPi / 180.0;

std::vector<Dimension> pose_space() {
  return {{"theta", 5 * kDegree}, {"phi", 5 * kDegree, 2 * kPi}, {"alpha", 5 * kDegree, 2 * kPi},
          {"x", 6.0},             {"y", 6.0},                    {"scale", 0.05}};
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  double uniform(double lo, double hi) {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * double(z >> 11) * 0x1.0p-53;
  }
  double normal() {
    const double u = uniform(0x1.0p-53, 1.0), v = uniform(0.0, 1.0);
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2 * kPi * v);
  }

 private:
  std::uint64_t state_;
};

const Eigen::MatrixXd& votes(int count) {
  static std::map<int, Eigen::MatrixXd> cache;
  auto found = cache.find(count);
  if (found != cache.end()) return found->second;
  Random random{std::uint64_t(count)};
  const std::vector<Dimension> space = pose_space();
  const double lo[6] = {0, 0, 0, 0, 0, 0.5}, hi[6] = {kPi / 2, 2 * kPi, 2 * kPi, 320, 240, 2.0};
  Eigen::MatrixXd out(count, 6);
  const int clustered = count / 5, blobs = 8;
  double centres[blobs][6];
  for (auto& centre : centres)
    for (int d = 0; d < 6; ++d) centre[d] = random.uniform(lo[d] + 0.1 * (hi[d] - lo[d]), hi[d] - 0.1 * (hi[d] - lo[d]));
  for (int i = 0; i < count; ++i)
    for (int d = 0; d < 6; ++d)
      out(i, d) = i < clustered ? centres[i % blobs][d] + 0.4 * space[std::size_t(d)].bandwidth * random.normal()
                                : random.uniform(lo[d], hi[d]);
  return cache.emplace(count, std::move(out)).first->second;
}

MeanShift mean_shift(Search search, Kernel kernel = Kernel::flat) {
  MeanShiftOptions options;
  options.search = search;
  options.kernel = kernel;
  return MeanShift(pose_space(), options);
}

double thread_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void run(benchmark::State& state, Search search, Kernel kernel) {
  const Eigen::MatrixXd& data = votes(int(state.range(0)));
  const MeanShift clustering = mean_shift(search, kernel);
  std::size_t modes = 0, best = 0;
  for (auto _ : state) {
    const auto result = clustering.cluster(data);
    modes = result.size();
    best = result.empty() ? 0 : result.front().votes.size();
  }
  state.counters["modes"] = double(modes);
  state.counters["best_votes"] = double(best);
}

void BM_ClusterGrid(benchmark::State& state) { run(state, Search::grid, Kernel::flat); }
BENCHMARK(BM_ClusterGrid)->ArgName("votes")->Arg(1000)->Arg(10000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);

void BM_ClusterBruteForce(benchmark::State& state) { run(state, Search::brute_force, Kernel::flat); }
BENCHMARK(BM_ClusterBruteForce)->ArgName("votes")->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// The other kernels on the grid, for information.
void BM_ClusterGridGaussian(benchmark::State& state) { run(state, Search::grid, Kernel::gaussian); }
BENCHMARK(BM_ClusterGridGaussian)->ArgName("votes")->Arg(1000)->Arg(10000)->Arg(20000)->Unit(benchmark::kMillisecond);
void BM_ClusterGridEpanechnikov(benchmark::State& state) { run(state, Search::grid, Kernel::epanechnikov); }
BENCHMARK(BM_ClusterGridEpanechnikov)->ArgName("votes")->Arg(20000)->Unit(benchmark::kMillisecond);

// The goals as ratios, one run: brute force over grid at 1k and 10k votes, and the
// grid's time for 20k (goal well under 50 ms).
void BM_ClusterRatios(benchmark::State& state) {
  const MeanShift grid = mean_shift(Search::grid), brute = mean_shift(Search::brute_force);
  auto time = [](const MeanShift& m, const Eigen::MatrixXd& data) {
    const double start = thread_seconds();
    benchmark::DoNotOptimize(m.cluster(data).size());
    return thread_seconds() - start;
  };
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::vector<double> grid_1k, brute_1k, grid_10k, brute_10k, grid_20k;
  for (auto _ : state) {
    for (int round = 0; round < 5; ++round) {
      for (int k = 0; k < 3; ++k) grid_1k.push_back(time(grid, votes(1000))), brute_1k.push_back(time(brute, votes(1000)));
      for (int k = 0; k < 3; ++k) grid_10k.push_back(time(grid, votes(10000)));
      brute_10k.push_back(time(brute, votes(10000)));
      for (int k = 0; k < 3; ++k) grid_20k.push_back(time(grid, votes(20000)));
    }
  }
  state.counters["grid_1k_ms"] = 1e3 * median(grid_1k);
  state.counters["brute_1k_ms"] = 1e3 * median(brute_1k);
  state.counters["grid_10k_ms"] = 1e3 * median(grid_10k);
  state.counters["brute_10k_ms"] = 1e3 * median(brute_10k);
  state.counters["grid_20k_ms"] = 1e3 * median(grid_20k);  // goal: well under 50
  state.counters["brute_over_grid_1k"] = median(brute_1k) / median(grid_1k);
  state.counters["brute_over_grid_10k"] = median(brute_10k) / median(grid_10k);
}
BENCHMARK(BM_ClusterRatios)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
