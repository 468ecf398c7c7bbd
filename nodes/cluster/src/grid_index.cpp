#include "visatec/cluster/grid_index.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace visatec::cluster {

GridIndex::GridIndex(const Eigen::MatrixXd& points, const std::vector<double>& periods, double radius,
                     double cell_radii, int max_indexed_axes)
    : radius_(radius) {
  const Eigen::Index dims = points.rows();
  const std::size_t n = std::size_t(points.cols());
  if (std::size_t(dims) != periods.size())
    throw std::invalid_argument("GridIndex: " + std::to_string(periods.size()) + " periods for " +
                                std::to_string(dims) + " coordinates");
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("GridIndex: the radius must be positive and finite");
  if (!(cell_radii >= 2.0)) throw std::invalid_argument("GridIndex: cells must be at least two radii wide");
  max_indexed_axes = std::clamp(max_indexed_axes, 0, 16);

  // Candidate axes and how many cells each cuts the data into; keep the most
  // selective (an axis of one cell only costs look-ups).
  const double width = cell_radii * radius;
  struct Candidate {
    Axis axis;
    double cells;
  };
  std::vector<Candidate> candidates;
  for (Eigen::Index row = 0; row < dims && n > 0; ++row) {
    const double period = periods[std::size_t(row)];
    if (period > 0.0) {
      const auto count = cell_number(period / width);
      if (count >= 2) candidates.push_back({{int(row), period / double(count), count}, double(count)});
    } else {
      const double extent = points.row(row).maxCoeff() - points.row(row).minCoeff();
      if (extent > width) candidates.push_back({{int(row), width, 0}, extent / width});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.cells > b.cells; });
  if (int(candidates.size()) > max_indexed_axes) candidates.resize(std::size_t(max_indexed_axes));
  for (const Candidate& c : candidates) axes_.push_back(c.axis);
  std::sort(axes_.begin(), axes_.end(), [](const Axis& a, const Axis& b) { return a.row < b.row; });

  // Sort the points by cell, lexicographically, ties by input order.
  const std::size_t m = axes_.size();
  std::vector<std::int64_t> coords(n * m);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t a = 0; a < m; ++a) coords[i * m + a] = cell_of(axes_[a], points(axes_[a].row, Eigen::Index(i)));
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), std::size_t(0));
  std::stable_sort(order_.begin(), order_.end(), [&](std::size_t i, std::size_t j) {
    return std::lexicographical_compare(coords.begin() + std::ptrdiff_t(i * m), coords.begin() + std::ptrdiff_t(i * m + m),
                                        coords.begin() + std::ptrdiff_t(j * m), coords.begin() + std::ptrdiff_t(j * m + m));
  });
  sorted_.resize(dims, Eigen::Index(n));
  for (std::size_t k = 0; k < n; ++k) sorted_.col(Eigen::Index(k)) = points.col(Eigen::Index(order_[k]));

  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t* here = coords.data() + order_[k] * m;
    if (k == 0 || !std::equal(here, here + m, coords.data() + order_[k - 1] * m)) {
      cell_begin_.push_back(k);
      cell_coords_.insert(cell_coords_.end(), here, here + m);
    }
  }
  if (n > 0) cell_begin_.push_back(n);
  if (cell_count() >= std::size_t(UINT32_MAX)) throw std::invalid_argument("GridIndex: too many cells");

  std::uint64_t capacity = 16;
  while (capacity < 2 * cell_count()) capacity *= 2;
  table_.assign(capacity, 0);
  table_mask_ = capacity - 1;
  for (std::size_t c = 0; c < cell_count(); ++c) {
    std::uint64_t hash = 0;
    for (std::size_t a = 0; a < m; ++a) hash ^= mix(cell_coords_[c * m + a], int(a));
    std::uint64_t slot = hash & table_mask_;
    while (table_[slot] != 0) slot = (slot + 1) & table_mask_;
    table_[slot] = std::uint32_t(c + 1);
  }
}

std::int64_t GridIndex::cell_of(const Axis& axis, double value) const {
  const auto cell = cell_number(value / axis.width);
  return axis.count > 0 ? std::clamp<std::int64_t>(cell, 0, axis.count - 1) : cell;
}

std::uint64_t GridIndex::mix(std::int64_t cell, int axis) {
  // splitmix64 of the cell number, salted per axis.
  std::uint64_t z = std::uint64_t(cell) + 0x9E3779B97F4A7C15ull * std::uint64_t(axis + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::int64_t GridIndex::find(const std::int64_t* cell, std::uint64_t hash) const {
  const std::size_t m = axes_.size();
  for (std::uint64_t slot = hash & table_mask_;; slot = (slot + 1) & table_mask_) {
    const std::uint32_t entry = table_[slot];
    if (entry == 0) return -1;
    const std::size_t c = entry - 1;
    const std::int64_t* stored = cell_coords_.data() + c * m;
    std::size_t a = 0;
    while (a < m && cell[a] == stored[a]) ++a;  // not std::equal: that calls memcmp, slower for 6 numbers
    if (a == m) return std::int64_t(c);
  }
}

}  // namespace visatec::cluster
