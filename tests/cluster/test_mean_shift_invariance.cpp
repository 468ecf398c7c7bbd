// Properties: the modes do not depend on the order of the votes, on which
// representative of an angle a vote uses, or on votes far away; translating a
// plain axis translates the modes; scaling the weights scales only the confidence.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "synthetic_votes.hpp"
#include "visatec/cluster/mean_shift.hpp"

using namespace visatec::cluster;
using visatec::cluster::testing::Blob;
using visatec::cluster::testing::make_votes;
using visatec::cluster::testing::Random;

namespace {

constexpr double kTwoPi = 6.283185307179586;

const std::vector<Dimension> kSpace{{"phi", 0.1, kTwoPi}, {"alpha", 0.1, kTwoPi}, {"x", 5.0}, {"scale", 0.05}};

Eigen::MatrixXd votes_4d(std::uint64_t seed) {
  Eigen::Vector4d sigma(0.03, 0.03, 1.5, 0.015);
  const std::vector<Blob> blobs{{Eigen::Vector4d(0.02, 3.0, 100.0, 1.0), sigma, 250},
                                {Eigen::Vector4d(2.0, kTwoPi - 0.03, 200.0, 0.8), sigma, 180},
                                {Eigen::Vector4d(4.0, 1.0, 50.0, 1.2), sigma, 120}};
  Eigen::MatrixXd votes = make_votes(blobs, 300, Eigen::Vector4d(0, 0, 0, 0.5), Eigen::Vector4d(kTwoPi, kTwoPi, 320, 1.5), seed);
  for (Eigen::Index i = 0; i < votes.rows(); ++i) votes(i, 0) = wrap(votes(i, 0), kTwoPi), votes(i, 1) = wrap(votes(i, 1), kTwoPi);
  return votes;
}

void require_same_modes(const std::vector<Mode>& a, const std::vector<Mode>& b, double tolerance_bandwidths,
                        const Eigen::VectorXd& offset = Eigen::VectorXd::Zero(4)) {
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO("mode " << k);
    CHECK(a[k].votes == b[k].votes);
    for (int d = 0; d < 4; ++d) {
      const Dimension& dim = kSpace[std::size_t(d)];
      CHECK(std::abs(difference(a[k].position[d] + offset[d], b[k].position[d], dim.period)) < tolerance_bandwidths * dim.bandwidth);
      CHECK(a[k].spread[d] == Approx(b[k].spread[d]).epsilon(1e-6).margin(1e-12));
    }
    CHECK(a[k].confidence == Approx(b[k].confidence).epsilon(1e-9));
  }
}

}  // namespace

TEST_CASE("Permuting the votes permutes the vote indices of the same modes", "[cluster]") {
  const Eigen::MatrixXd votes = votes_4d(1);
  Random random(2);
  Eigen::VectorXd weights(votes.rows());
  for (Eigen::Index i = 0; i < weights.size(); ++i) weights[i] = random.uniform(0.5, 2.0);
  std::vector<std::size_t> permutation(std::size_t(votes.rows()));
  std::iota(permutation.begin(), permutation.end(), std::size_t(0));
  for (std::size_t i = permutation.size() - 1; i > 0; --i) std::swap(permutation[i], permutation[random.next() % (i + 1)]);
  Eigen::MatrixXd shuffled(votes.rows(), votes.cols());
  Eigen::VectorXd shuffled_weights(weights.size());
  for (std::size_t i = 0; i < permutation.size(); ++i) {
    shuffled.row(Eigen::Index(i)) = votes.row(Eigen::Index(permutation[i]));
    shuffled_weights[Eigen::Index(i)] = weights[Eigen::Index(permutation[i])];
  }
  for (Kernel kernel : {Kernel::flat, Kernel::gaussian}) {
    INFO(kernel_name(kernel));
    MeanShiftOptions options;
    options.kernel = kernel;
    options.tolerance = 1e-7;
    const MeanShift mean_shift(kSpace, options);
    const std::vector<Mode> original = mean_shift.cluster(votes, weights);
    std::vector<Mode> permuted = mean_shift.cluster(shuffled, shuffled_weights);
    for (Mode& mode : permuted) {
      for (std::size_t& i : mode.votes) i = permutation[i];
      std::sort(mode.votes.begin(), mode.votes.end());
    }
    CHECK(original.size() > 3);
    require_same_modes(original, permuted, 1e-5);
  }
}

TEST_CASE("Adding whole periods to angles leaves the modes as they are", "[cluster]") {
  const Eigen::MatrixXd votes = votes_4d(3);
  Eigen::MatrixXd turned = votes;
  for (Eigen::Index i = 0; i < votes.rows(); ++i) {
    turned(i, 0) += kTwoPi * double(int(i % 3) - 1);  // -2 pi, 0, +2 pi
    turned(i, 1) += 2 * kTwoPi;
  }
  const MeanShift mean_shift(kSpace);
  const std::vector<Mode> original = mean_shift.cluster(votes);
  const std::vector<Mode> moved = mean_shift.cluster(turned);
  require_same_modes(original, moved, 1e-9);
  for (const Mode& mode : moved) CHECK((mode.position[0] >= 0.0 && mode.position[0] < kTwoPi));
}

TEST_CASE("Translating a plain axis translates the modes", "[cluster]") {
  const Eigen::MatrixXd votes = votes_4d(4);
  Eigen::MatrixXd moved = votes;
  moved.col(2).array() += 37.5;
  const MeanShift mean_shift(kSpace);
  Eigen::VectorXd offset = Eigen::VectorXd::Zero(4);
  offset[2] = 37.5;
  require_same_modes(mean_shift.cluster(votes), mean_shift.cluster(moved), 1e-9, offset);
}

TEST_CASE("Confidence ignores far votes and scales with the weights", "[cluster]") {
  const Eigen::MatrixXd votes = votes_4d(5);
  const MeanShift mean_shift(kSpace);
  const std::vector<Mode> original = mean_shift.cluster(votes);
  SECTION("a second query with twice the votes, the new ones far away") {
    Eigen::MatrixXd more(2 * votes.rows(), 4);
    more << votes, votes;
    more.bottomRows(votes.rows()).col(2).array() += 1000.0;
    const std::vector<Mode> modes = mean_shift.cluster(more);
    // Every mode is now there twice, with the same confidence.
    REQUIRE(modes.size() == 2 * original.size());
    for (std::size_t k = 0; k < 6; ++k) CHECK(modes[k].confidence == Approx(original[k / 2].confidence).epsilon(1e-9));
  }
  SECTION("all weights times 7") {
    const std::vector<Mode> heavy = mean_shift.cluster(votes, Eigen::VectorXd::Constant(votes.rows(), 7.0));
    REQUIRE(heavy.size() == original.size());
    for (std::size_t k = 0; k < original.size(); ++k) {
      CHECK(heavy[k].votes == original[k].votes);
      CHECK(heavy[k].density == Approx(original[k].density).epsilon(1e-9));
      CHECK(heavy[k].confidence == Approx(7 * original[k].confidence).epsilon(1e-9));
      CHECK(original[k].confidence == Approx(original[k].density * double(original[k].votes.size())).epsilon(1e-12));
    }
  }
}
