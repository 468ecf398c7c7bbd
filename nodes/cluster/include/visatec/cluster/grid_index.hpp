#pragma once
// Uniform grid hashing of points for fixed-radius neighbour queries, with
// periodic axes. Points are stored sorted by cell; a query visits the cells
// that the cube of half-side `radius` around it overlaps (at most two per axis,
// as cells are at least two radii wide), found in an open-addressing table.
//
// Why a grid and not a k-d tree: mean shift asks one fixed radius (the kernel's
// support) again and again, which a grid answers with a handful of hash look-ups
// and no descent; periodic axes are a modulo on the cell number, where a tree
// needs its boxes tested against wrapped intervals or a query per image.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace visatec::cluster {

// floor(x) as a cell number, saturated at +-2^52 (NaN: 0). Converting a double
// beyond int64's range to an integer is undefined behaviour, and a vote may lie
// that far out (a corrupt database's 1e196); cells past the bound share a
// number, which costs look-ups, not correctness: every user of a cell tests the
// distance of what it holds.
inline std::int64_t cell_number(double x) {
  constexpr double kFarthest = 4503599627370496.0;  // 2^52
  const double cell = std::floor(x);
  return std::isnan(cell) ? 0 : std::int64_t(std::clamp(cell, -kFarthest, kFarthest));
}

class GridIndex {
 public:
  // points: one column per point (already in the units in which `radius` is
  // given); periods: per row, 0 for a plain axis, else the period, with the
  // coordinates in [0, period). cell_radii: cell width in radii (>= 2).
  // Indexes at most max_indexed_axes axes, those cut into the most cells.
  GridIndex(const Eigen::MatrixXd& points, const std::vector<double>& periods, double radius,
            double cell_radii = 4.0, int max_indexed_axes = 8);

  // Calls visit(begin, end) for ranges of sorted_points() columns that hold
  // every point within `radius` of `at` (and others: the caller tests distance).
  template <class Visit>
  void for_each_range(const double* at, Visit&& visit) const;

  // The points, columns in cell order; original_index(k) is column k's column in the input.
  const Eigen::MatrixXd& sorted_points() const { return sorted_; }
  std::size_t original_index(std::size_t k) const { return order_[k]; }
  const std::vector<std::size_t>& order() const { return order_; }
  std::size_t cell_count() const { return cell_begin_.empty() ? 0 : cell_begin_.size() - 1; }
  int indexed_axes() const { return int(axes_.size()); }

 private:
  struct Axis {
    int row;              // which coordinate
    double width;         // cell width
    std::int64_t count;   // number of cells around the period; 0 for a plain axis
  };
  std::int64_t cell_of(const Axis& axis, double value) const;
  static std::uint64_t mix(std::int64_t cell, int axis);
  std::int64_t find(const std::int64_t* cell, std::uint64_t hash) const;

  double radius_ = 0.0;
  std::vector<Axis> axes_;
  Eigen::MatrixXd sorted_;
  std::vector<std::size_t> order_;
  std::vector<std::int64_t> cell_coords_;   // axes_.size() per cell
  std::vector<std::size_t> cell_begin_;     // cell c holds sorted columns [begin[c], begin[c+1])
  std::vector<std::uint32_t> table_;        // open addressing: cell + 1, 0 = empty
  std::uint64_t table_mask_ = 0;
};

template <class Visit>
void GridIndex::for_each_range(const double* at, Visit&& visit) const {
  const std::size_t m = axes_.size();
  if (cell_count() == 0) return;
  if (m == 0) {
    visit(std::size_t(0), std::size_t(sorted_.cols()));
    return;
  }
  // Per axis the 1 to 3 distinct cells the interval [at - r, at + r] touches
  // (widened by a rounding margin), and their hash terms.
  constexpr int kMaxAxes = 16;
  std::int64_t options[kMaxAxes][3];
  std::uint64_t hashes[kMaxAxes][3];
  int option_count[kMaxAxes];
  const double margin = 1e-9 * (1.0 + radius_);
  for (std::size_t a = 0; a < m; ++a) {
    const Axis& axis = axes_[a];
    const double v = at[axis.row];
    std::int64_t lo = cell_number((v - radius_ - margin) / axis.width);
    std::int64_t hi = cell_number((v + radius_ + margin) / axis.width);
    int count = 0;
    if (axis.count > 0) {
      if (hi - lo + 1 >= axis.count) lo = 0, hi = axis.count - 1;
      for (std::int64_t c = lo; c <= hi && count < 3; ++c) {
        const std::int64_t wrapped = ((c % axis.count) + axis.count) % axis.count;
        bool seen = false;
        for (int k = 0; k < count; ++k) seen = seen || options[a][k] == wrapped;
        if (!seen) options[a][count++] = wrapped;
      }
    } else {
      for (std::int64_t c = lo; c <= hi && count < 3; ++c) options[a][count++] = c;
    }
    option_count[a] = count;
    for (int k = 0; k < count; ++k) hashes[a][k] = mix(options[a][k], int(a));
  }
  // Odometer over the combinations.
  int digit[kMaxAxes] = {};
  std::int64_t cell[kMaxAxes];
  for (;;) {
    std::uint64_t hash = 0;
    for (std::size_t a = 0; a < m; ++a) {
      cell[a] = options[a][digit[a]];
      hash ^= hashes[a][digit[a]];
    }
    const std::int64_t c = find(cell, hash);
    if (c >= 0) visit(cell_begin_[std::size_t(c)], cell_begin_[std::size_t(c) + 1]);
    std::size_t a = 0;
    while (a < m && ++digit[a] == option_count[a]) digit[a++] = 0;
    if (a == m) break;
  }
}

}  // namespace visatec::cluster
