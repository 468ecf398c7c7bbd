// Mean shift on analytic cases: a symmetric lattice (mode and density known in
// closed form), a Gaussian mixture with known centres, clusters that straddle
// the wrap-around of an angle, and weights on a two-point set.
#include <catch2/catch.hpp>

#include <cmath>

#include "synthetic_votes.hpp"
#include "visatec/cluster/mean_shift.hpp"

using namespace visatec::cluster;
using visatec::cluster::testing::Blob;
using visatec::cluster::testing::make_votes;

namespace {

constexpr double kTwoPi = 6.283185307179586;

// The 27 points c + s * h * {-1, 0, 1}^3.
Eigen::MatrixXd lattice(const Eigen::Vector3d& centre, const Eigen::Vector3d& bandwidth, double s) {
  Eigen::MatrixXd votes(27, 3);
  int row = 0;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c, ++row)
        votes.row(row) = centre.transpose() + s * Eigen::RowVector3d(a * bandwidth[0], b * bandwidth[1], c * bandwidth[2]);
  return votes;
}

double circular_distance(double a, double b) { return std::abs(difference(a, b, kTwoPi)); }

}  // namespace

TEST_CASE("A symmetric lattice has its mode at the centre with the analytic density", "[cluster]") {
  const Eigen::Vector3d centre(1.5, -2.0, 40.0), bandwidth(0.5, 2.0, 10.0);
  const double s = 0.3;
  const Eigen::MatrixXd votes = lattice(centre, bandwidth, s);
  const std::vector<Dimension> dims{{"a", bandwidth[0]}, {"b", bandwidth[1]}, {"c", bandwidth[2]}};
  // Per kernel the density at the centre, sum over the lattice of k(r^2) / 27 with
  // r^2 = j s^2 for the 1, 6, 12, 8 points with j = 0, 1, 2, 3 offset axes.
  const double s2 = s * s;
  struct Case {
    Kernel kernel;
    double density;
  };
  const Case cases[] = {
      {Kernel::flat, (1 + 6 * (1 - s2) + 12 * (1 - 2 * s2) + 8 * (1 - 3 * s2)) / 27.0},
      {Kernel::epanechnikov,
       (1 + 6 * std::pow(1 - s2, 2) + 12 * std::pow(1 - 2 * s2, 2) + 8 * std::pow(1 - 3 * s2, 2)) / 27.0},
      {Kernel::gaussian, (1 + 6 * std::exp(-s2 / 2) + 12 * std::exp(-s2) + 8 * std::exp(-1.5 * s2)) / 27.0},
  };
  for (const Case& c : cases) {
    INFO(kernel_name(c.kernel));
    MeanShiftOptions options;
    options.kernel = c.kernel;
    options.tolerance = 1e-10;
    const std::vector<Mode> modes = MeanShift(dims, options).cluster(votes);
    REQUIRE(modes.size() == 1);
    const Mode& mode = modes[0];
    for (int d = 0; d < 3; ++d) CHECK(mode.position[d] == Approx(centre[d]).margin(1e-9 * bandwidth[d]));
    CHECK(mode.votes.size() == 27);
    CHECK(mode.weight == Approx(27.0));
    CHECK(mode.density == Approx(c.density).epsilon(1e-9));
    CHECK(mode.confidence == Approx(27.0 * c.density).epsilon(1e-9));
    // 9 of 27 votes at 0 on each axis, 18 at +-s h: RMS s h sqrt(2/3).
    for (int d = 0; d < 3; ++d) CHECK(mode.spread[d] == Approx(s * bandwidth[d] * std::sqrt(2.0 / 3.0)).epsilon(1e-9));
  }
}

TEST_CASE("The modes of a Gaussian mixture are its centres, ranked by their votes", "[cluster]") {
  // Three blobs of 400, 250 and 120 votes (sigma a quarter bandwidth) and 150 votes
  // of clutter in 3-D.
  const Eigen::Vector3d sigma(0.05, 0.5, 2.5);  // bandwidths 0.2, 2, 10
  const std::vector<Blob> blobs{{Eigen::Vector3d(1.0, 10.0, 100.0), sigma, 400},
                                {Eigen::Vector3d(3.0, -6.0, 50.0), sigma, 250},
                                {Eigen::Vector3d(-2.0, 4.0, 0.0), sigma, 120}};
  const Eigen::MatrixXd votes =
      make_votes(blobs, 150, Eigen::Vector3d(-5, -20, -100), Eigen::Vector3d(5, 20, 200), 11);
  const std::vector<Dimension> dims{{"a", 0.2}, {"b", 2.0}, {"c", 10.0}};
  for (Kernel kernel : {Kernel::flat, Kernel::epanechnikov, Kernel::gaussian}) {
    INFO(kernel_name(kernel));
    MeanShiftOptions options;
    options.kernel = kernel;
    options.tolerance = 1e-7;
    const MeanShift mean_shift(dims, options);
    const std::vector<Mode> modes = mean_shift.cluster(votes);
    REQUIRE(modes.size() >= 3);
    int first = 0;
    for (std::size_t b = 0; b < blobs.size(); ++b) {
      const Mode& mode = modes[b];
      INFO("blob " << b);
      // The sample mode of n votes lies within a few sigma / sqrt(n) of the centre.
      for (int d = 0; d < 3; ++d) CHECK(std::abs(mode.position[d] - blobs[b].centre[d]) < 0.25 * sigma[d]);
      std::size_t own = 0, other_blobs = 0;
      for (std::size_t i : mode.votes) {
        const bool mine = int(i) >= first && int(i) < first + blobs[b].count;
        own += mine;
        other_blobs += !mine && int(i) < 770;  // rows 770 on are clutter
      }
      CHECK(other_blobs == 0);
      CHECK(own >= std::size_t(0.98 * blobs[b].count));
      CHECK(mode.votes.size() <= std::size_t(blobs[b].count) + 3);  // at most a few clutter votes join
      first += blobs[b].count;
      // A density maximum: the density over all votes is lower a little way off along every axis.
      const double peak = mean_shift.density(mode.position, votes);
      CHECK(peak == Approx(mode.density * mode.weight / double(votes.rows())).epsilon(0.05));
      for (int d = 0; d < 3; ++d)
        for (double step : {-0.1, 0.1}) {
          Eigen::VectorXd off = mode.position;
          off[d] += step * dims[std::size_t(d)].bandwidth;
          CHECK(mean_shift.density(off, votes) < peak);
        }
    }
    for (std::size_t k = 1; k < modes.size(); ++k) CHECK(modes[k - 1].confidence >= modes[k].confidence);
    // The clutter makes only weak modes.
    CHECK(modes[3].confidence < 0.1 * modes[2].confidence);
  }
}

TEST_CASE("A cluster straddling the wrap-around of an angle is one mode at its circular mean", "[cluster]") {
  const std::vector<Dimension> periodic{{"phi", 0.2, kTwoPi}};
  const double centre = 0.02;
  Eigen::MatrixXd votes(7, 1);
  for (int k = -3; k <= 3; ++k) votes(k + 3, 0) = wrap(centre + 0.05 * k, kTwoPi);  // 6.163 .. 0.17
  REQUIRE(votes(0, 0) > 6.0);
  for (Kernel kernel : {Kernel::flat, Kernel::epanechnikov, Kernel::gaussian}) {
    INFO(kernel_name(kernel));
    MeanShiftOptions options;
    options.kernel = kernel;
    options.tolerance = 1e-10;
    const std::vector<Mode> modes = MeanShift(periodic, options).cluster(votes);
    REQUIRE(modes.size() == 1);
    CHECK(modes[0].votes.size() == 7);
    CHECK(circular_distance(modes[0].position[0], centre) < 1e-9);
    CHECK(modes[0].position[0] >= 0.0);
    CHECK(modes[0].position[0] < kTwoPi);
    CHECK(modes[0].spread[0] == Approx(0.05 * std::sqrt(4.0)).epsilon(1e-9));  // RMS of 0.05 * {-3..3}
  }
  // The same numbers on a plain axis fall apart into the votes near 0 and those near 2 pi.
  const std::vector<Dimension> plain{{"phi", 0.2}};
  CHECK(MeanShift(plain).cluster(votes).size() == 2);
}

TEST_CASE("Weights move a mode across the wrap-around to the weighted circular mean", "[cluster]") {
  // Votes at -0.1 (weight 1) and +0.1 (weight 3) on a circle, flat kernel wide enough
  // for both: the mode is the weighted mean -0.1 + 0.2 * 3/4 = 0.05.
  const std::vector<Dimension> dims{{"alpha", 0.5, kTwoPi}};
  Eigen::MatrixXd votes(2, 1);
  votes << kTwoPi - 0.1, 0.1;
  const std::vector<Mode> modes = MeanShift(dims).cluster(votes, Eigen::Vector2d(1.0, 3.0));
  REQUIRE(modes.size() == 1);
  CHECK(modes[0].position[0] == Approx(0.05).margin(1e-12));
  CHECK(modes[0].weight == Approx(4.0));
}

TEST_CASE("Weights shift the mode of two votes as the analytic fixed point says", "[cluster]") {
  Eigen::MatrixXd votes(2, 1);
  votes << 0.0, 1.0;
  const Eigen::Vector2d weights(1.0, 3.0);
  SECTION("flat: the weighted mean, with its spread, density and confidence") {
    // Bandwidth 2: each vote sees the other, one step reaches 3/4 and stays.
    const std::vector<Mode> modes = MeanShift({{"x", 2.0}}).cluster(votes, weights);
    REQUIRE(modes.size() == 1);
    const Mode& mode = modes[0];
    CHECK(mode.position[0] == Approx(0.75).margin(1e-12));
    CHECK(mode.votes == std::vector<std::size_t>{0, 1});
    CHECK(mode.spread[0] == Approx(std::sqrt((0.75 * 0.75 + 3 * 0.25 * 0.25) / 4)).epsilon(1e-12));
    const double density = (1 * (1 - std::pow(0.75 / 2, 2)) + 3 * (1 - std::pow(0.25 / 2, 2))) / 4;
    CHECK(mode.density == Approx(density).epsilon(1e-12));
    CHECK(mode.confidence == Approx(4 * density).epsilon(1e-12));
  }
  SECTION("gaussian: the root of y = 3 g(y - 1) / (g(y) + 3 g(y - 1))") {
    auto g = [](double r) { return std::exp(-0.5 * r * r); };
    auto f = [&](double y) { return y - 3 * g(y - 1) / (g(y) + 3 * g(y - 1)); };
    double lo = 0.0, hi = 1.0;  // f(0) < 0 < f(1); the density is unimodal (separation 1 < 2 bandwidths)
    for (int k = 0; k < 200; ++k) (f(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
    MeanShiftOptions options;
    options.kernel = Kernel::gaussian;
    options.tolerance = 1e-12;
    options.max_iterations = 10000;
    const std::vector<Mode> modes = MeanShift({{"x", 1.0}}, options).cluster(votes, weights);
    REQUIRE(modes.size() == 1);
    CHECK(modes[0].position[0] == Approx(lo).margin(1e-9));
    CHECK(lo > 0.75);  // the Gaussian pulls further towards the heavy vote than the plain mean
  }
  SECTION("a weight of 2 is the same as the vote twice") {
    Eigen::MatrixXd three(3, 1);
    three << 0.0, 1.0, 1.0;
    const std::vector<Mode> weighted = MeanShift({{"x", 2.0}}).cluster(votes, Eigen::Vector2d(1.0, 2.0));
    const std::vector<Mode> repeated = MeanShift({{"x", 2.0}}).cluster(three);
    REQUIRE(weighted.size() == 1);
    REQUIRE(repeated.size() == 1);
    CHECK(weighted[0].position[0] == Approx(repeated[0].position[0]).margin(1e-12));
    CHECK(weighted[0].confidence == Approx(repeated[0].confidence).epsilon(1e-12));
    CHECK(weighted[0].position[0] == Approx(2.0 / 3.0).margin(1e-12));
  }
}

TEST_CASE("A blob straddling zero on two angles and a position is found in 3-D", "[cluster]") {
  const std::vector<Dimension> dims{{"phi", 0.1, kTwoPi}, {"alpha", 0.1, kTwoPi}, {"x", 4.0}};
  const std::vector<Blob> blobs{{Eigen::Vector3d(0.0, kTwoPi - 0.01, 120.0), Eigen::Vector3d(0.03, 0.03, 1.0), 300},
                                {Eigen::Vector3d(3.0, 1.0, 40.0), Eigen::Vector3d(0.03, 0.03, 1.0), 100}};
  Eigen::MatrixXd votes = make_votes(blobs, 100, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(kTwoPi, kTwoPi, 320), 5);
  const std::vector<Mode> modes = MeanShift(dims).cluster(votes);
  REQUIRE(modes.size() >= 2);
  CHECK(circular_distance(modes[0].position[0], 0.0) < 0.01);
  CHECK(circular_distance(modes[0].position[1], kTwoPi - 0.01) < 0.01);
  CHECK(modes[0].position[2] == Approx(120.0).margin(0.3));
  CHECK(modes[0].votes.size() >= 295);
  CHECK(modes[0].spread[0] == Approx(0.03).epsilon(0.15));  // circular: not the 3.1 of a plain RMS
  CHECK(modes[1].position[2] == Approx(40.0).margin(0.5));
}
