#pragma once
// Weighted mean-shift clustering in a space whose axes each have a bandwidth
// and may be periodic (seed 4.2.2, 4.3.3, 4.5.1): every vote climbs the kernel
// density estimate by mean-shift steps ("filtering"); the points where they
// stop are grouped into modes ("clustering"); each mode gets its votes, their
// weight and spread, and a confidence; the modes come ranked, best first.
//
// Distances are measured in bandwidths: r^2 = sum_d (difference_d / bandwidth_d)^2,
// along a periodic axis the shortest way round, and every mean along it is the
// circular one (the mean of the wrapped differences to the current point, then
// wrapped into [0, period)): a cluster that straddles 0 / 2 pi is one mode.
//
// Confidence (the seed's "estimated probability of the cluster mean multiplied
// with the number of votes in the cluster", 4.2.2), precisely, for a mode at m
// with member votes C (those whose climb ended there), weights w_i, and k the
// density profile of the kernel (kernel.hpp, k(0) = 1):
//
//   density    = sum_{i in C} w_i k(r^2(m, x_i)) / sum_{i in C} w_i       in [0, 1]
//   confidence = density * sum_{i in C} w_i  =  sum_{i in C} w_i k(r^2(m, x_i))
//
// density is the kernel estimate of the probability of the mean under the
// cluster's own votes, relative to a cluster whose votes all sit at the mean
// (1); the number of votes is counted with their weights, so with unit weights
// confidence = density * |C|, an effective number of votes, exactly the seed's
// product; with weights that are other algorithms' confidences (multi-cue, 4.5.2)
// two agreeing guesses of 0.6 (1.2) beat a lone guess of 0.9. Normalised this
// way it is comparable across queries: it is dimensionless (k(0) = 1, not divided
// by a volume in bandwidth units, so neither the units nor the number of axes
// change its scale) and it does not depend on how many other votes the query
// had (background votes elsewhere leave it unchanged). A threshold on it ("at
// least 5 effective votes") means the same for every image.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "visatec/cluster/dimension.hpp"
#include "visatec/cluster/kernel.hpp"

namespace visatec::cluster {

// How a step finds the votes around a point.
enum class Search {
  grid,         // GridIndex over bandwidth-scaled coordinates: for real use
  brute_force,  // every vote, O(n^2) per sweep: the reference the grid is tested against
};

struct MeanShiftOptions {
  // Default flat: its support is one bandwidth (the Gaussian's is `gaussian_cutoff`,
  // 3^6 = 729 times the volume in 6-D, so many more votes per step), a step is a
  // plain weighted mean, and the climb of the Epanechnikov density it performs
  // stops exactly after finitely many steps (Comaniciu & Meer 2002, theorem 1).
  // Gaussian gives a smoother density (fewer small modes from scattered votes) at
  // several times the cost.
  Kernel kernel = Kernel::flat;
  double gaussian_cutoff = 3.0;  // Gaussian support, in bandwidths (weight exp(-4.5) = 1.1 % there)
  double tolerance = 1e-3;       // a climb stops when a step moves less than this, in bandwidths
  int max_iterations = 100;      // and in any case after this many steps
  double merge_radius = 0.5;     // end points closer than this (bandwidths) form one mode
  // A climb that comes within this (bandwidths) of an earlier climb's end stops
  // and ends there (0: every vote climbs to its own end). It saves most steps in
  // dense clusters; ends closer than merge_radius are one mode anyway, so it moves
  // modes by at most about `tolerance`. At most merge_radius.
  double capture_radius = 0.25;
  std::size_t min_votes = 1;     // modes with fewer votes are dropped
  std::size_t max_modes = 0;     // keep the best this many; 0: all
  Search search = Search::grid;
};

struct Mode {
  Eigen::VectorXd position;          // in the axes' units, periodic ones in [0, period)
  std::vector<std::size_t> votes;    // rows of the input whose climb ended here, ascending
  double weight = 0.0;               // sum of their weights
  Eigen::VectorXd spread;            // per axis: weighted RMS of (vote - position), circular on periodic axes
  double density = 0.0;              // see the header comment, in [0, 1]
  double confidence = 0.0;           // density * weight (= density * votes.size() for unit weights)
};

class MeanShift {
 public:
  // Throws std::invalid_argument naming the axis for a bandwidth that is not
  // positive and finite, a negative or non-finite period, a period shorter than
  // two kernel supports (a vote would be near a point twice), and for options
  // out of range. At most 16 axes.
  explicit MeanShift(std::vector<Dimension> dimensions, MeanShiftOptions options = {});

  // points: one row per vote, one column per axis; weights: one per vote (>= 0),
  // or empty for all 1. No votes gives no modes. Throws std::invalid_argument for
  // a wrong column count, a weight count that is not the vote count, a negative
  // or non-finite weight or a non-finite coordinate (naming the row and axis).
  std::vector<Mode> cluster(const Eigen::Ref<const Eigen::MatrixXd>& points,
                            const Eigen::Ref<const Eigen::VectorXd>& weights = Eigen::VectorXd()) const;

  // The filtering alone: where each vote's climb ends, one row per vote.
  Eigen::MatrixXd filter(const Eigen::Ref<const Eigen::MatrixXd>& points,
                         const Eigen::Ref<const Eigen::VectorXd>& weights = Eigen::VectorXd()) const;

  // The kernel density estimate at `at` over all the votes, normalised like
  // Mode::density: sum_i w_i k(r^2(at, x_i)) / sum_i w_i (0 for no weight).
  double density(const Eigen::Ref<const Eigen::VectorXd>& at, const Eigen::Ref<const Eigen::MatrixXd>& points,
                 const Eigen::Ref<const Eigen::VectorXd>& weights = Eigen::VectorXd()) const;

  const std::vector<Dimension>& dimensions() const { return dimensions_; }
  const MeanShiftOptions& options() const { return options_; }

 private:
  std::vector<Dimension> dimensions_;
  MeanShiftOptions options_;
};

}  // namespace visatec::cluster
