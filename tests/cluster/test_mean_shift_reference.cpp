// The grid index against brute force: the same neighbours, and mean shift on
// the grid gives the modes of the O(n^2) reference, in 6-D with periodic axes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "synthetic_votes.hpp"
#include "visatec/cluster/grid_index.hpp"
#include "visatec/cluster/mean_shift.hpp"

using namespace visatec::cluster;
using visatec::cluster::testing::Blob;
using visatec::cluster::testing::make_votes;
using visatec::cluster::testing::Random;

namespace {

constexpr double kTwoPi = 6.283185307179586;

// The pose estimators' space (theta, phi, alpha, x, y, scale), phi and alpha periodic.
std::vector<Dimension> pose_space() {
  return {{"theta", 0.08}, {"phi", 0.08, kTwoPi}, {"alpha", 0.08, kTwoPi},
          {"x", 6.0},      {"y", 6.0},            {"scale", 0.05}};
}

Eigen::MatrixXd pose_votes(int clustered, int clutter, std::uint64_t seed) {
  Random random(seed);
  std::vector<Blob> blobs;
  Eigen::VectorXd sigma(6);
  sigma << 0.03, 0.03, 0.03, 2.0, 2.0, 0.02;
  for (int b = 0; b < 6; ++b) {
    Eigen::VectorXd centre(6);
    // Two blobs sit on the wrap-around of phi or alpha.
    centre << random.uniform(0.2, 1.4), b == 0 ? 0.01 : random.uniform(0, kTwoPi), b == 1 ? kTwoPi - 0.02 : random.uniform(0, kTwoPi),
        random.uniform(20, 300), random.uniform(20, 220), random.uniform(0.7, 1.4);
    blobs.push_back({centre, sigma, clustered / 6});
  }
  Eigen::VectorXd lo(6), hi(6);
  lo << 0, 0, 0, 0, 0, 0.5;
  hi << 1.6, kTwoPi, kTwoPi, 320, 240, 1.6;
  Eigen::MatrixXd votes = make_votes(blobs, clutter, lo, hi, seed + 1);
  for (Eigen::Index i = 0; i < votes.rows(); ++i) votes(i, 1) = wrap(votes(i, 1), kTwoPi), votes(i, 2) = wrap(votes(i, 2), kTwoPi);
  return votes;
}

}  // namespace

TEST_CASE("The grid index finds every point within the radius, across the wrap-around", "[cluster]") {
  Random random(3);
  const int n = 3000;
  // Scaled units: periods of 20 and 5 (only two cells of 2 radii), a plain axis.
  const std::vector<double> periods{20.0, 5.0, 0.0, 0.0};
  Eigen::MatrixXd points(4, n);
  for (int i = 0; i < n; ++i) points.col(i) << random.uniform(0, 20), random.uniform(0, 5), random.uniform(-30, 30), random.uniform(0, 8);
  points.col(0) << 19.9999999, 0.0, 1.0, 1.0;  // neighbours across both wrap-arounds
  points.col(1) << 0.0, 4.9999999, 1.0, 1.0;
  auto distance2 = [&](const double* a, const double* b) {
    double r2 = 0;
    for (int d = 0; d < 4; ++d) {
      const double diff = periods[std::size_t(d)] > 0 ? difference(a[d], b[d], periods[std::size_t(d)]) : a[d] - b[d];
      r2 += diff * diff;
    }
    return r2;
  };
  for (double cell_radii : {2.0, 4.0}) {
    INFO("cell width " << cell_radii << " radii");
    const double radius = 1.25;
    const GridIndex grid(points, periods, radius, cell_radii);
    CHECK(grid.indexed_axes() >= 3);
    CHECK(grid.cell_count() > 50);
    for (int q = 0; q < 400; ++q) {
      Eigen::Vector4d at = q < 200 ? Eigen::Vector4d(points.col(q))
                                   : Eigen::Vector4d(random.uniform(0, 20), random.uniform(0, 5), random.uniform(-32, 32), random.uniform(-1, 9));
      std::set<std::size_t> expected, found;
      for (int i = 0; i < n; ++i)
        if (distance2(points.col(i).data(), at.data()) < radius * radius) expected.insert(std::size_t(i));
      grid.for_each_range(at.data(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k)
          if (distance2(grid.sorted_points().col(Eigen::Index(k)).data(), at.data()) < radius * radius)
            CHECK(found.insert(grid.original_index(k)).second);  // each point at most once
      });
      REQUIRE(found == expected);
    }
    std::set<std::size_t> wrapped;
    grid.for_each_range(points.col(0).data(), [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) wrapped.insert(grid.original_index(k));
    });
    CHECK(wrapped.count(1) == 1);
  }
}

TEST_CASE("Mean shift on the grid gives the brute-force reference's modes in 6-D", "[cluster]") {
  const Eigen::MatrixXd votes = pose_votes(1200, 800, 21);
  Random random(8);
  Eigen::VectorXd weights(votes.rows());
  for (Eigen::Index i = 0; i < weights.size(); ++i) weights[i] = random.uniform(0.2, 1.0);
  for (auto [kernel, capture] : {std::pair{Kernel::flat, 0.25}, std::pair{Kernel::flat, 0.0}, std::pair{Kernel::epanechnikov, 0.25},
                                  std::pair{Kernel::gaussian, 0.25}, std::pair{Kernel::gaussian, 0.0}}) {
    INFO(kernel_name(kernel) << ", capture radius " << capture);
    MeanShiftOptions options;
    options.kernel = kernel;
    options.capture_radius = capture;
    options.tolerance = 1e-6;
    options.max_iterations = 1000;
    MeanShiftOptions brute = options;
    brute.search = Search::brute_force;
    const std::vector<Dimension> dims = pose_space();
    const std::vector<Mode> grid_modes = MeanShift(dims, options).cluster(votes, weights);
    const std::vector<Mode> reference = MeanShift(dims, brute).cluster(votes, weights);
    REQUIRE(grid_modes.size() == reference.size());
    CHECK(reference.size() >= 6);
    for (std::size_t k = 0; k < reference.size(); ++k) {
      INFO("mode " << k);
      CHECK(grid_modes[k].votes == reference[k].votes);
      for (int d = 0; d < 6; ++d)
        CHECK(std::abs(difference(grid_modes[k].position[d], reference[k].position[d], dims[std::size_t(d)].period)) <
              1e-4 * dims[std::size_t(d)].bandwidth);
      CHECK(grid_modes[k].confidence == Approx(reference[k].confidence).epsilon(1e-6));
      CHECK(grid_modes[k].weight == Approx(reference[k].weight).epsilon(1e-12));
    }
    // The six blobs are the six best modes, each with nearly all of its 200 votes.
    for (std::size_t k = 0; k < 6; ++k) CHECK(reference[k].votes.size() >= 190);
  }
}

TEST_CASE("Filtering on the grid ends every vote where the reference does", "[cluster]") {
  const Eigen::MatrixXd votes = pose_votes(600, 400, 4);
  MeanShiftOptions options;
  options.tolerance = 1e-8;
  MeanShiftOptions brute = options;
  brute.search = Search::brute_force;
  const Eigen::MatrixXd a = MeanShift(pose_space(), options).filter(votes);
  const Eigen::MatrixXd b = MeanShift(pose_space(), brute).filter(votes);
  REQUIRE(a.rows() == votes.rows());
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (int d = 0; d < 6; ++d) {
      const Dimension dim = pose_space()[std::size_t(d)];
      worst = std::max(worst, std::abs(difference(a(i, d), b(i, d), dim.period)) / dim.bandwidth);
    }
  CHECK(worst < 1e-6);
}
