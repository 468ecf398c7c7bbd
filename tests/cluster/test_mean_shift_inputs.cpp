// Degenerate and wrong input: no votes, one vote, zero weights; every invalid
// bandwidth, period, option and vote is one std::invalid_argument naming it.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "visatec/cluster/grid_index.hpp"
#include "visatec/cluster/mean_shift.hpp"

using namespace visatec::cluster;
using Catch::Matchers::Contains;

namespace {
constexpr double kTwoPi = 6.283185307179586;
const std::vector<Dimension> kSpace{{"theta", 0.1}, {"phi", 0.1, kTwoPi}, {"x", 4.0}};
}  // namespace

TEST_CASE("No votes give no modes, one vote one mode of confidence 1", "[cluster]") {
  const MeanShift mean_shift(kSpace);
  CHECK(mean_shift.cluster(Eigen::MatrixXd(0, 3)).empty());
  CHECK(mean_shift.filter(Eigen::MatrixXd(0, 3)).rows() == 0);
  Eigen::MatrixXd one(1, 3);
  one << 0.5, -0.25, 17.0;
  const std::vector<Mode> modes = mean_shift.cluster(one);
  REQUIRE(modes.size() == 1);
  CHECK(modes[0].position[0] == 0.5);
  CHECK(modes[0].position[1] == Approx(kTwoPi - 0.25));
  CHECK(modes[0].position[2] == 17.0);
  CHECK(modes[0].votes == std::vector<std::size_t>{0});
  CHECK(modes[0].density == 1.0);
  CHECK(modes[0].confidence == 1.0);
  CHECK(modes[0].spread.isZero());
}

TEST_CASE("Votes of weight zero neither move nor count", "[cluster]") {
  Eigen::MatrixXd votes(3, 3);
  votes << 0.5, 1.0, 10.0, 0.52, 1.0, 10.0, 0.6, 1.0, 10.0;
  const std::vector<Mode> modes = MeanShift(kSpace).cluster(votes, Eigen::Vector3d(1.0, 1.0, 0.0));
  REQUIRE(modes.size() == 1);
  CHECK(modes[0].position[0] == Approx(0.51));
  CHECK(modes[0].weight == 2.0);
  CHECK(modes[0].votes.size() == 3);
  const std::vector<Mode> none = MeanShift(kSpace).cluster(votes, Eigen::Vector3d::Zero());
  for (const Mode& mode : none) CHECK(mode.confidence == 0.0);
}

TEST_CASE("Votes beyond any cell number, as a corrupt file's, form their own mode", "[cluster]") {
  // 1e196 bandwidths is past int64's range: a cell number is saturated there
  // (UBSan found the undefined conversion through a fuzzed two_d database).
  Eigen::MatrixXd votes(8, 3);
  for (int i = 0; i < 5; ++i) votes.row(i) << 0.5, 1.0, 2.0;
  for (int i = 5; i < 8; ++i) votes.row(i) << 1e196, 1.0, -1e196;
  for (Search search : {Search::grid, Search::brute_force}) {
    MeanShiftOptions options;
    options.search = search;
    const std::vector<Mode> modes = MeanShift(kSpace, options).cluster(votes);
    REQUIRE(modes.size() == 2);
    CHECK(modes[0].votes == std::vector<std::size_t>{0, 1, 2, 3, 4});
    CHECK(modes[0].position[0] == Approx(0.5));
    CHECK(modes[0].position[2] == Approx(2.0));
    CHECK(modes[1].votes == std::vector<std::size_t>{5, 6, 7});
    CHECK(modes[1].position[0] == Approx(1e196));
    CHECK(modes[1].position[2] == Approx(-1e196));
  }
  CHECK(cell_number(1e196) == cell_number(1e300));
  CHECK(cell_number(-1e196) == -cell_number(1e196));
  CHECK(cell_number(std::numeric_limits<double>::quiet_NaN()) == 0);
  CHECK(cell_number(-2.5) == -3);
}

TEST_CASE("min_votes and max_modes keep the best modes", "[cluster]") {
  Eigen::MatrixXd votes(6, 3);
  votes << 0.5, 1, 10, 0.5, 1, 10, 0.5, 1, 10, 1.5, 1, 10, 1.5, 1, 10, 2.5, 1, 10;
  MeanShiftOptions options;
  CHECK(MeanShift(kSpace, options).cluster(votes).size() == 3);
  options.min_votes = 2;
  const std::vector<Mode> two = MeanShift(kSpace, options).cluster(votes);
  REQUIRE(two.size() == 2);
  CHECK(two[0].votes.size() == 3);
  CHECK(two[1].votes.size() == 2);
  options.min_votes = 1;
  options.max_modes = 1;
  const std::vector<Mode> best = MeanShift(kSpace, options).cluster(votes);
  REQUIRE(best.size() == 1);
  CHECK(best[0].position[0] == 0.5);
}

TEST_CASE("A bad bandwidth or period is an error naming the axis", "[cluster]") {
  auto with = [](Dimension phi) { return std::vector<Dimension>{{"theta", 0.1}, phi, {"x", 4.0}}; };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(MeanShift(with({"phi", 0.0, kTwoPi})), Contains("axis 1 ('phi'): bandwidth must be positive") && Contains("got 0"));
  CHECK_THROWS_WITH(MeanShift(with({"phi", -0.1, kTwoPi})), Contains("axis 1 ('phi'): bandwidth") && Contains("-0.1"));
  CHECK_THROWS_WITH(MeanShift(with({"phi", nan, kTwoPi})), Contains("axis 1 ('phi'): bandwidth"));
  CHECK_THROWS_WITH(MeanShift({{"", 0.0}}), Contains("axis 0: bandwidth"));
  CHECK_THROWS_WITH(MeanShift(with({"phi", 0.1, -1.0})), Contains("axis 1 ('phi'): period"));
  CHECK_THROWS_WITH(MeanShift(with({"phi", 3.5, kTwoPi})), Contains("axis 1 ('phi'): the flat kernel reaches 3.5") && Contains("half the period"));
  MeanShiftOptions gaussian;
  gaussian.kernel = Kernel::gaussian;
  CHECK_THROWS_WITH(MeanShift(with({"phi", 1.5, kTwoPi}), gaussian), Contains("axis 1 ('phi'): the gaussian kernel reaches 4.5"));
  CHECK_THROWS_AS(MeanShift({}), std::invalid_argument);
  CHECK_THROWS_AS(MeanShift(std::vector<Dimension>(17, Dimension{"", 1.0})), std::invalid_argument);
}

TEST_CASE("Bad options are errors naming the option", "[cluster]") {
  auto bad = [](auto change) {
    MeanShiftOptions options;
    change(options);
    return options;
  };
  CHECK_THROWS_WITH(MeanShift(kSpace, bad([](auto& o) { o.tolerance = 0; })), Contains("tolerance"));
  CHECK_THROWS_WITH(MeanShift(kSpace, bad([](auto& o) { o.max_iterations = 0; })), Contains("max_iterations"));
  CHECK_THROWS_WITH(MeanShift(kSpace, bad([](auto& o) { o.merge_radius = 0; })), Contains("merge_radius"));
  CHECK_THROWS_WITH(MeanShift(kSpace, bad([](auto& o) { o.merge_radius = 1.5; })), Contains("merge_radius"));
  CHECK_THROWS_WITH(MeanShift(kSpace, bad([](auto& o) { o.kernel = Kernel::gaussian, o.gaussian_cutoff = -1; })),
                    Contains("gaussian_cutoff"));
}

TEST_CASE("Bad votes are errors naming the vote and axis", "[cluster]") {
  const MeanShift mean_shift(kSpace);
  Eigen::MatrixXd votes = Eigen::MatrixXd::Constant(4, 3, 0.5);
  CHECK_THROWS_WITH(mean_shift.cluster(Eigen::MatrixXd::Zero(4, 2)), Contains("2 columns") && Contains("3 axes"));
  CHECK_THROWS_WITH(mean_shift.cluster(votes, Eigen::VectorXd::Ones(3)), Contains("3 weights for 4 votes"));
  CHECK_THROWS_WITH(mean_shift.cluster(votes, Eigen::Vector4d(1, 1, -1, 1)), Contains("vote 2: weight -1"));
  CHECK_THROWS_WITH(mean_shift.cluster(votes, Eigen::Vector4d(1, 1, 1, std::numeric_limits<double>::infinity())),
                    Contains("vote 3: weight inf"));
  votes(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(mean_shift.cluster(votes), Contains("vote 1, axis 2 ('x'): coordinate nan is not finite"));
  CHECK_THROWS_WITH(mean_shift.density(Eigen::Vector2d(0, 0), Eigen::MatrixXd::Zero(1, 3)), Contains("2 coordinates"));
}
