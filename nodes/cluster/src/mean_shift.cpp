#include "visatec/cluster/mean_shift.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_map>
#include <stdexcept>

#include "visatec/cluster/grid_index.hpp"

namespace visatec::cluster {

namespace {

constexpr int kMaxAxes = 16;

std::string axis_label(const std::vector<Dimension>& dims, std::size_t d) {
  std::string label = "axis " + std::to_string(d);
  if (!dims[d].name.empty()) label += " ('" + dims[d].name + "')";
  return label;
}

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("mean shift: " + what); }

// The votes in bandwidth units, one column each, periodic axes wrapped into
// [0, period / bandwidth).
struct Scaled {
  Eigen::MatrixXd points;
  Eigen::VectorXd weights;
  double periods[kMaxAxes];  // 0: plain axis
  double halves[kMaxAxes];   // half the period, +inf for a plain axis
  int dims = 0;
};

void scale_periods(const std::vector<Dimension>& dims, Scaled& out) {
  out.dims = int(dims.size());
  for (std::size_t d = 0; d < dims.size(); ++d) {
    out.periods[d] = dims[d].period > 0.0 ? dims[d].period / dims[d].bandwidth : 0.0;
    out.halves[d] = dims[d].period > 0.0 ? 0.5 * out.periods[d] : std::numeric_limits<double>::infinity();
  }
}

Scaled scale(const std::vector<Dimension>& dims, const Eigen::Ref<const Eigen::MatrixXd>& points,
             const Eigen::Ref<const Eigen::VectorXd>& weights) {
  if (points.cols() != Eigen::Index(dims.size()))
    fail("the votes have " + std::to_string(points.cols()) + " columns, the space has " +
         std::to_string(dims.size()) + " axes");
  const Eigen::Index n = points.rows();
  if (weights.size() != 0 && weights.size() != n)
    fail(std::to_string(weights.size()) + " weights for " + std::to_string(n) + " votes");
  Scaled out;
  scale_periods(dims, out);
  out.points.resize(Eigen::Index(dims.size()), n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (std::size_t d = 0; d < dims.size(); ++d) {
      const double value = points(i, Eigen::Index(d));
      if (!std::isfinite(value)) fail("vote " + std::to_string(i) + ", " + axis_label(dims, d) + ": coordinate " + number(value) + " is not finite");
      out.points(Eigen::Index(d), i) = wrap(value / dims[d].bandwidth, out.periods[d]);
    }
  if (weights.size() == 0) {
    out.weights = Eigen::VectorXd::Ones(n);
  } else {
    for (Eigen::Index i = 0; i < n; ++i)
      if (!(weights[i] >= 0.0) || !std::isfinite(weights[i]))
        fail("vote " + std::to_string(i) + ": weight " + number(weights[i]) + " must be finite and not negative");
    out.weights = weights;
  }
  return out;
}

inline double wrapped_difference(double a, double b, double period, double half) {
  double d = a - b;
  if (d > half) d -= period;
  else if (d < -half) d += period;
  return d;
}

double squared_distance(const double* a, const double* b, const Scaled& space) {
  double r2 = 0.0;
  for (int j = 0; j < space.dims; ++j) {
    const double d = wrapped_difference(a[j], b[j], space.periods[j], space.halves[j]);
    r2 += d * d;
  }
  return r2;
}

template <Kernel K>
inline double window(double r2) {
  if constexpr (K == Kernel::flat) return 1.0;
  else if constexpr (K == Kernel::epanechnikov) return 1.0 - r2;
  else return std::exp(-0.5 * r2);
}

// Adds the window-weighted differences (x_k - y) of the votes [begin, end)
// within the support to `sum`, and their window weights to `total`. The votes
// are stored by coordinate (`coords + j * stride + k`), so that for a fixed
// axis count (Axes > 0) the loop runs branch-free on SIMD lanes; Axes = 0:
// space.dims at run time.
template <Kernel K, int Axes>
inline void accumulate(const double* coords, std::size_t stride, const double* weights, std::size_t begin,
                       std::size_t end, const double* y, const Scaled& space, double support2, double* sum,
                       double& total) {
  if constexpr (Axes > 0) {
    double s[Axes] = {};
    double t = 0.0;
    double yy[Axes], period[Axes], half[Axes];
    for (int j = 0; j < Axes; ++j) yy[j] = y[j], period[j] = space.periods[j], half[j] = space.halves[j];
#pragma omp simd reduction(+ : t, s[:Axes])
    for (std::size_t k = begin; k < end; ++k) {
      double d[Axes];
      double r2 = 0.0;
      for (int j = 0; j < Axes; ++j) {
        double diff = coords[std::size_t(j) * stride + k] - yy[j];
        diff = diff > half[j] ? diff - period[j] : diff;
        diff = diff < -half[j] ? diff + period[j] : diff;
        d[j] = diff;
        r2 += diff * diff;
      }
      const double g = r2 < support2 ? weights[k] * window<K>(r2) : 0.0;
      t += g;
      for (int j = 0; j < Axes; ++j) s[j] += g * d[j];
    }
    total += t;
    for (int j = 0; j < Axes; ++j) sum[j] += s[j];
  } else {
    const int dims = space.dims;
    double d[kMaxAxes];
    for (std::size_t k = begin; k < end; ++k) {
      double r2 = 0.0;
      for (int j = 0; j < dims; ++j) {
        d[j] = wrapped_difference(coords[std::size_t(j) * stride + k], y[j], space.periods[j], space.halves[j]);
        r2 += d[j] * d[j];
      }
      if (!(r2 < support2)) continue;
      const double g = weights[k] * window<K>(r2);
      total += g;
      for (int j = 0; j < dims; ++j) sum[j] += g * d[j];
    }
  }
}

// Ends of earlier climbs, hashed by the cell (of width capture_radius) they lie
// in; a climb that comes within capture_radius of one stops there. Only the
// climb's own cell is looked at: a capture missed at a cell border costs steps,
// not correctness.
class Ends {
 public:
  Ends(const Scaled& space, double radius) : space_(space), radius_(radius) {}
  bool enabled() const { return radius_ > 0.0; }
  // The end within the radius of y, or -1.
  std::ptrdiff_t near(const double* y) const {
    const auto found = cells_.find(key(y));
    if (found == cells_.end()) return -1;
    for (std::size_t e : found->second)
      if (squared_distance(ends_.data() + e * std::size_t(space_.dims), y) < radius_ * radius_) return std::ptrdiff_t(e);
    return -1;
  }
  const double* end(std::size_t e) const { return ends_.data() + e * std::size_t(space_.dims); }
  void add(const double* y) {
    cells_[key(y)].push_back(ends_.size() / std::size_t(space_.dims));
    ends_.insert(ends_.end(), y, y + space_.dims);
  }

 private:
  std::uint64_t key(const double* y) const {
    std::uint64_t hash = 0x9E3779B97F4A7C15ull;
    for (int j = 0; j < space_.dims; ++j) {
      auto cell = cell_number(y[j] / radius_);
      if (space_.periods[j] > 0.0) {
        const auto count = std::max<std::int64_t>(1, cell_number(space_.periods[j] / radius_));
        cell = std::clamp<std::int64_t>(cell, 0, count - 1);
      }
      hash ^= std::uint64_t(cell) + 0x9E3779B97F4A7C15ull + (hash << 6) + (hash >> 2);
    }
    return hash;
  }
  double squared_distance(const double* a, const double* b) const {
    double r2 = 0.0;
    for (int j = 0; j < space_.dims; ++j) {
      const double d = wrapped_difference(a[j], b[j], space_.periods[j], space_.halves[j]);
      r2 += d * d;
    }
    return r2;
  }
  const Scaled& space_;
  double radius_;
  std::vector<double> ends_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

struct Climbed {
  Eigen::MatrixXd ends;     // one column per vote, in input order, scaled units
  Eigen::VectorXd windows;  // the window weight around each end
};

// Every vote climbs from where it is. `ranges(y, visit)` lists the storage
// column ranges that hold y's neighbours; storage column k is vote order[k].
template <Kernel K, int Axes, class Ranges>
Climbed climb_all(const Scaled& space, const Eigen::MatrixXd& storage, const Eigen::VectorXd& storage_weights,
                  const std::vector<std::size_t>& order, const MeanShiftOptions& options, double support,
                  Ranges&& ranges) {
  const int dims = space.dims;
  const std::size_t n = std::size_t(storage.cols());
  Climbed out{Eigen::MatrixXd(dims, Eigen::Index(n)), Eigen::VectorXd(Eigen::Index(n))};
  const double support2 = support * support;
  const double tolerance2 = options.tolerance * options.tolerance;
  const double* data = storage.data();
  const Eigen::MatrixXd by_coordinate = storage.transpose();  // one column per axis, for accumulate
  const double* coords = by_coordinate.data();
  const double* weights = storage_weights.data();
  Ends ends(space, options.capture_radius);
  std::vector<double> end_windows;
  // Climbs in the lexicographic order of the votes, not in storage order: which
  // climb captures which then depends neither on the order of the input nor on
  // the search, so the grid and the brute force, and permuted inputs, agree.
  std::vector<std::size_t> sequence(n);
  std::iota(sequence.begin(), sequence.end(), std::size_t(0));
  if (ends.enabled())
    std::sort(sequence.begin(), sequence.end(), [&](std::size_t a, std::size_t b) {
      const double* pa = data + a * std::size_t(dims);
      const double* pb = data + b * std::size_t(dims);
      if (std::lexicographical_compare(pa, pa + dims, pb, pb + dims)) return true;
      if (std::lexicographical_compare(pb, pb + dims, pa, pa + dims)) return false;
      return order[a] < order[b];
    });
  double y[kMaxAxes], sum[kMaxAxes];
  for (std::size_t k : sequence) {
    std::copy_n(data + k * std::size_t(dims), dims, y);
    double total = 0.0;
    std::ptrdiff_t captured = ends.enabled() ? ends.near(y) : -1;
    for (int iteration = 0; iteration < options.max_iterations && captured < 0; ++iteration) {
      std::fill_n(sum, dims, 0.0);
      total = 0.0;
      ranges(y, [&](std::size_t begin, std::size_t end) {
        accumulate<K, Axes>(coords, n, weights, begin, end, y, space, support2, sum, total);
      });
      if (!(total > 0.0)) break;  // no weight around: the point stays
      double moved2 = 0.0;
      for (int j = 0; j < dims; ++j) {
        const double step = sum[j] / total;
        moved2 += step * step;
        y[j] = wrap(y[j] + step, space.periods[j]);
      }
      if (moved2 < tolerance2) break;
      if (ends.enabled()) captured = ends.near(y);
    }
    if (captured >= 0) {
      std::copy_n(ends.end(std::size_t(captured)), dims, y);
      total = end_windows[std::size_t(captured)];
    } else if (ends.enabled()) {
      ends.add(y);
      end_windows.push_back(total);
    }
    const auto column = Eigen::Index(order[k]);
    for (int j = 0; j < dims; ++j) out.ends(j, column) = y[j];
    out.windows[column] = total;
  }
  return out;
}

template <Kernel K, class Ranges>
Climbed climb_axes(const Scaled& space, const Eigen::MatrixXd& storage, const Eigen::VectorXd& weights,
                   const std::vector<std::size_t>& order, const MeanShiftOptions& options, double support,
                   Ranges&& ranges) {
  switch (space.dims) {  // the common spaces unrolled: 2-D image, 3-D, 4-D, the estimators' 6-D
    case 2: return climb_all<K, 2>(space, storage, weights, order, options, support, ranges);
    case 3: return climb_all<K, 3>(space, storage, weights, order, options, support, ranges);
    case 4: return climb_all<K, 4>(space, storage, weights, order, options, support, ranges);
    case 6: return climb_all<K, 6>(space, storage, weights, order, options, support, ranges);
    default: return climb_all<K, 0>(space, storage, weights, order, options, support, ranges);
  }
}

template <Kernel K>
Climbed climb(const Scaled& space, const MeanShiftOptions& options, double support) {
  const std::size_t n = std::size_t(space.points.cols());
  if (options.search == Search::brute_force) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t(0));
    return climb_axes<K>(space, space.points, space.weights, order, options, support,
                        [n](const double*, auto&& visit) { visit(std::size_t(0), n); });
  }
  const GridIndex grid(space.points, std::vector<double>(space.periods, space.periods + space.dims), support);
  Eigen::VectorXd weights(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) weights[Eigen::Index(k)] = space.weights[Eigen::Index(grid.original_index(k))];
  return climb_axes<K>(space, grid.sorted_points(), weights, grid.order(), options, support,
                      [&grid](const double* y, auto&& visit) { grid.for_each_range(y, visit); });
}

Climbed climb(const Scaled& space, const MeanShiftOptions& options) {
  const double support = support_radius(options.kernel, options.gaussian_cutoff);
  switch (options.kernel) {
    case Kernel::flat: return climb<Kernel::flat>(space, options, support);
    case Kernel::epanechnikov: return climb<Kernel::epanechnikov>(space, options, support);
    case Kernel::gaussian: return climb<Kernel::gaussian>(space, options, support);
  }
  fail("unknown kernel");
}

// Groups the ends: in order of decreasing window weight (ties by position), an
// end not yet taken starts a mode and takes every free end within merge_radius.
std::vector<std::vector<std::size_t>> group(const Scaled& space, const Climbed& climbed, const MeanShiftOptions& options,
                                            std::vector<std::size_t>& leaders) {
  const std::size_t n = std::size_t(climbed.ends.cols());
  const int dims = space.dims;
  const double* ends = climbed.ends.data();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (climbed.windows[Eigen::Index(a)] != climbed.windows[Eigen::Index(b)])
      return climbed.windows[Eigen::Index(a)] > climbed.windows[Eigen::Index(b)];
    const double* pa = ends + a * std::size_t(dims);
    const double* pb = ends + b * std::size_t(dims);
    if (std::lexicographical_compare(pa, pa + dims, pb, pb + dims)) return true;
    if (std::lexicographical_compare(pb, pb + dims, pa, pa + dims)) return false;
    return a < b;
  });
  const double radius2 = options.merge_radius * options.merge_radius;
  std::vector<std::ptrdiff_t> label(n, -1);
  std::vector<std::vector<std::size_t>> groups;
  auto take_near = [&](std::size_t leader, std::size_t candidate) {
    if (label[candidate] < 0 &&
        squared_distance(ends + leader * std::size_t(dims), ends + candidate * std::size_t(dims), space) < radius2)
      label[candidate] = label[leader];
  };
  auto start_group = [&](std::size_t i) {
    label[i] = std::ptrdiff_t(groups.size());
    groups.emplace_back();
    leaders.push_back(i);
  };
  if (options.search == Search::brute_force) {
    for (std::size_t i : order) {
      if (label[i] >= 0) continue;
      start_group(i);
      for (std::size_t j = 0; j < n; ++j) take_near(i, j);
    }
  } else {
    const GridIndex grid(climbed.ends, std::vector<double>(space.periods, space.periods + dims), options.merge_radius);
    for (std::size_t i : order) {
      if (label[i] >= 0) continue;
      start_group(i);
      grid.for_each_range(ends + i * std::size_t(dims), [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) take_near(i, grid.original_index(k));
      });
    }
  }
  for (std::size_t i = 0; i < n; ++i) groups[std::size_t(label[i])].push_back(i);
  return groups;
}

}  // namespace

MeanShift::MeanShift(std::vector<Dimension> dimensions, MeanShiftOptions options)
    : dimensions_(std::move(dimensions)), options_(options) {
  if (dimensions_.empty()) fail("the space needs at least one axis");
  if (dimensions_.size() > std::size_t(kMaxAxes))
    fail(std::to_string(dimensions_.size()) + " axes, at most " + std::to_string(kMaxAxes));
  if (options_.kernel != Kernel::flat && options_.kernel != Kernel::epanechnikov && options_.kernel != Kernel::gaussian)
    fail("unknown kernel");
  if (options_.kernel == Kernel::gaussian && (!(options_.gaussian_cutoff > 0.0) || !std::isfinite(options_.gaussian_cutoff)))
    fail("gaussian_cutoff must be positive and finite, got " + number(options_.gaussian_cutoff));
  if (!(options_.tolerance > 0.0) || !std::isfinite(options_.tolerance))
    fail("tolerance must be positive and finite, got " + number(options_.tolerance));
  if (options_.max_iterations < 1) fail("max_iterations must be at least 1, got " + std::to_string(options_.max_iterations));
  const double support = support_radius(options_.kernel, options_.gaussian_cutoff);
  if (!(options_.merge_radius > 0.0) || !(options_.merge_radius <= support))
    fail("merge_radius must be in (0, " + number(support) + "] bandwidths (the kernel's support), got " +
         number(options_.merge_radius));
  if (!(options_.capture_radius >= 0.0) || !(options_.capture_radius <= options_.merge_radius))
    fail("capture_radius must be in [0, merge_radius = " + number(options_.merge_radius) + "] bandwidths, got " +
         number(options_.capture_radius));
  for (std::size_t d = 0; d < dimensions_.size(); ++d) {
    const Dimension& dim = dimensions_[d];
    if (!(dim.bandwidth > 0.0) || !std::isfinite(dim.bandwidth))
      fail(axis_label(dimensions_, d) + ": bandwidth must be positive and finite, got " + number(dim.bandwidth));
    if (!(dim.period >= 0.0) || !std::isfinite(dim.period))
      fail(axis_label(dimensions_, d) + ": period must be 0 (not periodic) or positive and finite, got " + number(dim.period));
    if (dim.period > 0.0 && 2.0 * support * dim.bandwidth > dim.period)
      fail(axis_label(dimensions_, d) + ": the " + std::string(kernel_name(options_.kernel)) + " kernel reaches " +
           number(support * dim.bandwidth) + " (" + number(support) + " bandwidths) each way, more than half the period " +
           number(dim.period));
  }
}

Eigen::MatrixXd MeanShift::filter(const Eigen::Ref<const Eigen::MatrixXd>& points,
                                  const Eigen::Ref<const Eigen::VectorXd>& weights) const {
  const Scaled space = scale(dimensions_, points, weights);
  const Climbed climbed = climb(space, options_);
  Eigen::MatrixXd out(points.rows(), points.cols());
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    for (std::size_t d = 0; d < dimensions_.size(); ++d)
      out(i, Eigen::Index(d)) = wrap(climbed.ends(Eigen::Index(d), i) * dimensions_[d].bandwidth, dimensions_[d].period);
  return out;
}

double MeanShift::density(const Eigen::Ref<const Eigen::VectorXd>& at, const Eigen::Ref<const Eigen::MatrixXd>& points,
                          const Eigen::Ref<const Eigen::VectorXd>& weights) const {
  if (at.size() != Eigen::Index(dimensions_.size()))
    fail("a point of " + std::to_string(at.size()) + " coordinates in a space of " + std::to_string(dimensions_.size()) + " axes");
  const Scaled space = scale(dimensions_, points, weights);
  double y[kMaxAxes];
  for (std::size_t d = 0; d < dimensions_.size(); ++d) y[d] = wrap(at[Eigen::Index(d)] / dimensions_[d].bandwidth, space.periods[d]);
  double sum = 0.0, total = 0.0;
  for (Eigen::Index i = 0; i < space.points.cols(); ++i) {
    const double w = space.weights[i];
    sum += w * density_profile(options_.kernel, squared_distance(&space.points(0, i), y, space), options_.gaussian_cutoff);
    total += w;
  }
  return total > 0.0 ? sum / total : 0.0;
}

std::vector<Mode> MeanShift::cluster(const Eigen::Ref<const Eigen::MatrixXd>& points,
                                     const Eigen::Ref<const Eigen::VectorXd>& weights) const {
  const Scaled space = scale(dimensions_, points, weights);
  if (space.points.cols() == 0) return {};
  const Climbed climbed = climb(space, options_);
  std::vector<std::size_t> leaders;
  const std::vector<std::vector<std::size_t>> groups = group(space, climbed, options_, leaders);

  const int dims = space.dims;
  std::vector<Mode> modes;
  modes.reserve(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const std::vector<std::size_t>& members = groups[g];
    if (members.size() < options_.min_votes) continue;
    Mode mode;
    mode.votes = members;
    // Position: the weighted circular mean of the members' ends about the leader's.
    const double* leader = &climbed.ends(0, Eigen::Index(leaders[g]));
    double weight = 0.0;
    for (std::size_t i : members) weight += space.weights[Eigen::Index(i)];
    const bool unweighted = !(weight > 0.0);
    double mean[kMaxAxes] = {};
    for (std::size_t i : members) {
      const double w = unweighted ? 1.0 : space.weights[Eigen::Index(i)];
      for (int j = 0; j < dims; ++j)
        mean[j] += w * wrapped_difference(climbed.ends(j, Eigen::Index(i)), leader[j], space.periods[j], space.halves[j]);
    }
    const double normaliser = unweighted ? double(members.size()) : weight;
    double m[kMaxAxes];
    for (int j = 0; j < dims; ++j) m[j] = wrap(leader[j] + mean[j] / normaliser, space.periods[j]);
    // Spread, density and confidence from the members' votes.
    double spread2[kMaxAxes] = {};
    double kernel_sum = 0.0;
    for (std::size_t i : members) {
      const double w = unweighted ? 1.0 : space.weights[Eigen::Index(i)];
      double r2 = 0.0;
      for (int j = 0; j < dims; ++j) {
        const double d = wrapped_difference(space.points(j, Eigen::Index(i)), m[j], space.periods[j], space.halves[j]);
        spread2[j] += w * d * d;
        r2 += d * d;
      }
      if (!unweighted) kernel_sum += w * density_profile(options_.kernel, r2, options_.gaussian_cutoff);
    }
    mode.position.resize(dims);
    mode.spread.resize(dims);
    for (int j = 0; j < dims; ++j) {
      const Dimension& dim = dimensions_[std::size_t(j)];
      mode.position[j] = wrap(m[j] * dim.bandwidth, dim.period);
      mode.spread[j] = std::sqrt(spread2[j] / normaliser) * dim.bandwidth;
    }
    mode.weight = weight;
    mode.density = unweighted ? 0.0 : kernel_sum / weight;
    mode.confidence = kernel_sum;
    modes.push_back(std::move(mode));
  }
  std::sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) {
    if (a.confidence != b.confidence) return a.confidence > b.confidence;
    if (a.weight != b.weight) return a.weight > b.weight;
    if (a.votes.size() != b.votes.size()) return a.votes.size() > b.votes.size();
    return std::lexicographical_compare(a.position.data(), a.position.data() + a.position.size(), b.position.data(),
                                        b.position.data() + b.position.size());
  });
  if (options_.max_modes > 0 && modes.size() > options_.max_modes) modes.resize(options_.max_modes);
  return modes;
}

}  // namespace visatec::cluster
