// S22 by the separable correlator (seed 2.1.3) and by the direct sum (eq. 2.12).
#include "visatec/features/scene_tensor.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <set>
#include <tuple>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "cpu_dispatch.hpp"
#include "visatec/engine/parallel_for.hpp"

namespace visatec::features {
namespace {

// Compact (symmetric) index r of a 3x3 symmetric matrix: (0,0) (0,1) (0,2) (1,1) (1,2) (2,2).
constexpr int kCompactRow[6] = {0, 0, 0, 1, 1, 2};
constexpr int kCompactColumn[6] = {0, 1, 2, 1, 2, 2};
const double kSqrt2 = std::sqrt(2.0);
double compact_weight(int r) { return kCompactRow[r] == kCompactColumn[r] ? 1.0 : kSqrt2; }

// S20(x) entry r = x0^x0_power * x1^i * x2^j (eq. 2.1).
struct S20Monomial {
  int x0_power, i, j;
};
constexpr S20Monomial kS20[6] = {{2, 0, 0}, {1, 1, 0}, {1, 0, 1}, {0, 2, 0}, {0, 1, 1}, {0, 0, 2}};

// S02(x) = K T K^T entry s as terms coefficient * l0^l0_power * channel * x1^i * x2^j
// (eq. 2.8-2.10; the factors in the last column of table 2.2).
struct S02Term {
  double coefficient;
  int l0_power, channel, i, j;
};
const std::vector<S02Term>& s02_terms(int s) {
  static const std::vector<S02Term> terms[6] = {
      {{1, 0, 0, 2, 0}, {2, 0, 1, 1, 1}, {1, 0, 2, 0, 2}},  // x^T T x
      {{-1, 1, 0, 1, 0}, {-1, 1, 1, 0, 1}},                 // -l0 (a x1 + b x2)
      {{-1, 1, 1, 1, 0}, {-1, 1, 2, 0, 1}},                 // -l0 (b x1 + c x2)
      {{1, 2, 0, 0, 0}},                                    // l0^2 a
      {{1, 2, 1, 0, 0}},                                    // l0^2 b
      {{1, 2, 2, 0, 0}},                                    // l0^2 c
  };
  return terms[s];
}

// The moments the table needs, ordered by channel, then x2 power j, then x1 power i:
// each (channel, j) group shares one vertical correlation (fig. 2.4).
struct MomentKey {
  int channel, i, j;
  bool operator<(const MomentKey& o) const { return std::tie(channel, j, i) < std::tie(o.channel, o.j, o.i); }
  bool operator==(const MomentKey& o) const { return channel == o.channel && i == o.i && j == o.j; }
};
const std::vector<MomentKey>& moment_keys() {
  static const std::vector<MomentKey> keys = [] {
    std::vector<MomentKey> all;
    for (int r = 0; r < 6; ++r)
      for (int s = 0; s < 6; ++s)
        for (const S02Term& t : s02_terms(s)) all.push_back({t.channel, kS20[r].i + t.i, kS20[r].j + t.j});
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    return all;
  }();
  return keys;
}

std::vector<SceneTensorMoments::AssemblyTerm> assembly_terms(double x0, double l0) {
  std::vector<SceneTensorMoments::AssemblyTerm> terms;
  for (int r = 0; r < 6; ++r)
    for (int s = 0; s < 6; ++s)
      for (const S02Term& t : s02_terms(s)) {
        const double coefficient = compact_weight(r) * compact_weight(s) * std::pow(x0, kS20[r].x0_power) *
                                   std::pow(l0, t.l0_power) * t.coefficient;
        terms.push_back({r, s, SceneTensorMoments::index(t.channel, kS20[r].i + t.i, kS20[r].j + t.j), coefficient});
      }
  return terms;
}

// Several 1D correlations of one input at once, folded on the kernels' symmetry:
// out_n(x) = sum_k w_n(k) in(x + k), k in [-radius, radius], with the kernels
// g(k) k^p even or odd, so out_n = w_n(0) in(x) + sum_{k>0} w_n(k) (in(x+k) +- in(x-k)).
// The sums and differences are shared by all outputs. `taps[k + radius]` points at
// in(x + k) for x = 0 (a shifted row for a horizontal pass, a neighbouring row for a
// vertical one); `weights[n]` holds w_n(0..radius). `scratch` has (2 radius + 1) kBlock floats.
struct FoldedKernel {
  std::vector<float> half;  // w(0), ..., w(radius)
  bool odd = false;
};
constexpr int kBlock = 64;
using Lanes = float __attribute__((vector_size(32)));
// Eight floats at any float-aligned address (GCC vector extension, an unaligned load or store).
typedef float UnalignedLanes __attribute__((vector_size(32), aligned(4)));  // typedef: see UnalignedWideLanes

// Sixteen floats (one AVX-512 register, two AVX2 registers), aligned or not.
using WideLanes = float __attribute__((vector_size(64)));
// A typedef, not a using: clang ignores aligned(4) on an alias declaration
// (alignof 64 there, so every load and store here was undefined behaviour,
// UBSan in the asan preset's scene-tensor tests); gcc honours both (alignof 4).
typedef float UnalignedWideLanes __attribute__((vector_size(64), aligned(4)));
constexpr int kWide = 16;
constexpr int kWideGroups = kBlock / kWide;

// The outputs of one block of 16 Groups samples, from its centre samples and folded
// sums and differences (rows of kBlock floats): Groups accumulators of sixteen lanes,
// kept in registers over the taps. Only `width` outputs are stored.
template <int Groups>
[[gnu::always_inline]] inline void accumulate_block(const float* centre, const float* sums, const float* differences,
                                                    int radius, const FoldedKernel* const* kernels, float* const* out,
                                                    int outputs, int x0, int width) {
  for (int n = 0; n < outputs; ++n) {
    const FoldedKernel& kernel = *kernels[n];
    const float* folded = kernel.odd ? differences : sums;
    WideLanes acc[Groups];
    for (int v = 0; v < Groups; ++v)
      acc[v] = kernel.half[0] * *reinterpret_cast<const UnalignedWideLanes*>(centre + kWide * v);
    for (int k = 1; k <= radius; ++k) {
      const float w = kernel.half[std::size_t(k)];
      const float* f = folded + (k - 1) * kBlock;
      for (int v = 0; v < Groups; ++v) acc[v] += w * *reinterpret_cast<const UnalignedWideLanes*>(f + kWide * v);
    }
    float* __restrict o = out[n] + x0;
    if (width == kWide * Groups) {
      for (int v = 0; v < Groups; ++v) *reinterpret_cast<UnalignedWideLanes*>(o + kWide * v) = acc[v];
    } else {
      alignas(64) float lanes[kWide * Groups];
      for (int v = 0; v < Groups; ++v) *reinterpret_cast<WideLanes*>(lanes + kWide * v) = acc[v];
      std::copy(lanes, lanes + width, o);
    }
  }
}

// Sixteen outputs of up to Outputs kernels at x, the folded sums and differences
// formed in registers (no scratch): the path of every whole group of sixteen.
template <int Outputs>
[[gnu::always_inline]] inline void correlate_group(const float* const* taps, int radius, const float* const* half,
                                                   const bool* odd, float* const* out, int x) {
  WideLanes acc[Outputs];
  const WideLanes centre = *reinterpret_cast<const UnalignedWideLanes*>(taps[radius] + x);
  for (int n = 0; n < Outputs; ++n) acc[n] = half[n][0] * centre;
  for (int k = 1; k <= radius; ++k) {
    const WideLanes plus = *reinterpret_cast<const UnalignedWideLanes*>(taps[radius + k] + x);
    const WideLanes minus = *reinterpret_cast<const UnalignedWideLanes*>(taps[radius - k] + x);
    const WideLanes sum = plus + minus, difference = plus - minus;
    for (int n = 0; n < Outputs; ++n) acc[n] += half[n][k] * (odd[n] ? difference : sum);
  }
  for (int n = 0; n < Outputs; ++n) *reinterpret_cast<UnalignedWideLanes*>(out[n] + x) = acc[n];
}

template <int Outputs>
[[gnu::always_inline]] inline void correlate_groups(const float* const* taps, int radius,
                                                    const FoldedKernel* const* kernels, float* const* out,
                                                    int whole) {
  const float* half[Outputs];
  bool odd[Outputs];
  for (int n = 0; n < Outputs; ++n) half[n] = kernels[n]->half.data(), odd[n] = kernels[n]->odd;
  for (int x = 0; x < whole; x += kWide) correlate_group<Outputs>(taps, radius, half, odd, out, x);
}

VISATEC_TARGET_CLONES void correlate_folded(const float* const* taps, int radius, int count,
                                            const FoldedKernel* const* kernels, float* const* out,
                                            int outputs, float* scratch) {
  // Whole groups of sixteen outputs in registers, up to six kernels at a time.
  const int whole = count / kWide * kWide;
  for (int first = 0; first < outputs && whole > 0; first += 6) {
    const int n = std::min(6, outputs - first);
    const FoldedKernel* const* k = kernels + first;
    float* const* o = out + first;
    switch (n) {
      case 1: correlate_groups<1>(taps, radius, k, o, whole); break;
      case 2: correlate_groups<2>(taps, radius, k, o, whole); break;
      case 3: correlate_groups<3>(taps, radius, k, o, whole); break;
      case 4: correlate_groups<4>(taps, radius, k, o, whole); break;
      case 5: correlate_groups<5>(taps, radius, k, o, whole); break;
      default: correlate_groups<6>(taps, radius, k, o, whole);
    }
  }
  // The rest (fewer than sixteen): folded into the zero-padded scratch block, read
  // no further than the inputs.
  float* sums = scratch;  // [radius][kBlock]
  float* differences = scratch + radius * kBlock;
  float* padded_centre = scratch + 2 * radius * kBlock;
  for (int x0 = whole; x0 < count; x0 += kBlock) {
    const int width = std::min(kBlock, count - x0);
    const int groups = (width + kWide - 1) / kWide;
    for (int k = 1; k <= radius; ++k) {
      const float* __restrict plus = taps[radius + k] + x0;
      const float* __restrict minus = taps[radius - k] + x0;
      float* __restrict s = sums + (k - 1) * kBlock;
      float* __restrict d = differences + (k - 1) * kBlock;
      for (int x = 0; x < width; ++x) {
        s[x] = plus[x] + minus[x];
        d[x] = plus[x] - minus[x];
      }
      for (int x = width; x < kWide * groups; ++x) s[x] = d[x] = 0.0f;
    }
    const float* centre = taps[radius] + x0;
    if (width < kWide * groups) {
      std::copy(centre, centre + width, padded_centre);
      std::fill(padded_centre + width, padded_centre + kWide * groups, 0.0f);
      centre = padded_centre;
    }
    switch (groups) {
      case 1: accumulate_block<1>(centre, sums, differences, radius, kernels, out, outputs, x0, width); break;
      case 2: accumulate_block<2>(centre, sums, differences, radius, kernels, out, outputs, x0, width); break;
      case 3: accumulate_block<3>(centre, sums, differences, radius, kernels, out, outputs, x0, width); break;
      default: accumulate_block<kWideGroups>(centre, sums, differences, radius, kernels, out, outputs, x0, width);
    }
  }
}

// Small regions (the peak climbs' 3x3 tiles): rows of a few pixels make the
// row-wise passes above latency-bound, so a tile is computed by vertical passes
// vectorised along the columns of its zero-padded patch (all its columns in at most
// kTileGroups lane groups), then per moment and pixel one dot product along the row.
constexpr int kTileGroups = 4;
constexpr int kTileLanes = 8 * kTileGroups;
constexpr int kTilePowers = 5;  // x2 powers 0..4

struct TileChannel {
  std::vector<int> powers_j;  // the x2 powers of the channel's moments
  struct Moment {
    int index, i, power_slot;  // moment image, x1 power, slot of its x2 power in powers_j
  };
  std::vector<Moment> moments;
};

// `patch` holds rows (height + 2 radius) of kTileLanes floats, column c = image column
// x_first - radius + c; `vertical[p][v]` the weights g(v) v^p at v + radius;
// `horizontal[i][q]` the row weights of output column q (g(u) u^i at column q + radius + u).
template <int Groups, int Powers>
[[gnu::always_inline]] inline void tile_channel(const float* patch, int height, int width, int radius,
                                                const TileChannel& channel, const float (*vertical)[kTileLanes],
                                                const float (*const*horizontal)[kTileLanes],
                                                const std::array<cv::Mat, 37>& images) {
  const float* weights[Powers];
  for (int p = 0; p < Powers; ++p) weights[p] = vertical[channel.powers_j[std::size_t(p)]];
  for (int r = 0; r < height; ++r) {
    Lanes acc[Powers][Groups];
    for (int p = 0; p < Powers; ++p)
      for (int v = 0; v < Groups; ++v) acc[p][v] = Lanes{};
    for (int k = 0; k <= 2 * radius; ++k) {
      const float* row = patch + (r + k) * kTileLanes;
      Lanes samples[Groups];
      for (int v = 0; v < Groups; ++v) samples[v] = *reinterpret_cast<const UnalignedLanes*>(row + 8 * v);
      for (int p = 0; p < Powers; ++p) {
        const float w = weights[p][k];
        for (int v = 0; v < Groups; ++v) acc[p][v] += w * samples[v];
      }
    }
    // Indexed by a run-time slot below: a copy, so that `acc` stays in registers.
    alignas(32) float stored[Powers][8 * Groups];
    for (int p = 0; p < Powers; ++p)
      for (int v = 0; v < Groups; ++v) *reinterpret_cast<Lanes*>(stored[p] + 8 * v) = acc[p][v];
    for (const TileChannel::Moment& moment : channel.moments) {
      float* out = const_cast<float*>(images[std::size_t(moment.index)].ptr<float>(r));
      const float* values = stored[moment.power_slot];
      for (int q = 0; q < width; ++q) {
        const float* row_weights = horizontal[moment.i][q];
        Lanes sum = *reinterpret_cast<const Lanes*>(values) * *reinterpret_cast<const UnalignedLanes*>(row_weights);
        for (int v = 1; v < Groups; ++v)
          sum += *reinterpret_cast<const Lanes*>(values + 8 * v) * *reinterpret_cast<const UnalignedLanes*>(row_weights + 8 * v);
        out[q] = ((sum[0] + sum[4]) + (sum[1] + sum[5])) + ((sum[2] + sum[6]) + (sum[3] + sum[7]));
      }
    }
  }
}

template <int Groups>
[[gnu::always_inline]] inline void tile_channel_groups(const float* patch, int height, int width, int radius,
                                                       const TileChannel& channel, const float (*vertical)[kTileLanes],
                                                       const float (*const*horizontal)[kTileLanes],
                                                       const std::array<cv::Mat, 37>& images) {
  switch (channel.powers_j.size()) {
    case 1: tile_channel<Groups, 1>(patch, height, width, radius, channel, vertical, horizontal, images); break;
    case 2: tile_channel<Groups, 2>(patch, height, width, radius, channel, vertical, horizontal, images); break;
    case 3: tile_channel<Groups, 3>(patch, height, width, radius, channel, vertical, horizontal, images); break;
    case 4: tile_channel<Groups, 4>(patch, height, width, radius, channel, vertical, horizontal, images); break;
    default: tile_channel<Groups, kTilePowers>(patch, height, width, radius, channel, vertical, horizontal, images);
  }
}

VISATEC_TARGET_CLONES void compute_tile_channel(
    const float* patch, int height, int width, int radius, const TileChannel& channel,
    const float (*vertical)[kTileLanes], const float (*const*horizontal)[kTileLanes],
    const std::array<cv::Mat, 37>& images) {
  switch ((width + 2 * radius + 7) / 8) {
    case 1: tile_channel_groups<1>(patch, height, width, radius, channel, vertical, horizontal, images); break;
    case 2: tile_channel_groups<2>(patch, height, width, radius, channel, vertical, horizontal, images); break;
    case 3: tile_channel_groups<3>(patch, height, width, radius, channel, vertical, horizontal, images); break;
    default: tile_channel_groups<kTileGroups>(patch, height, width, radius, channel, vertical, horizontal, images);
  }
}

FoldedKernel folded_kernel(const cv::Mat& gauss, int power) {
  const int radius = gauss.rows / 2;
  FoldedKernel kernel;
  kernel.odd = power % 2 == 1;
  for (int k = 0; k <= radius; ++k)
    kernel.half.push_back(float(gauss.at<float>(k + radius) * std::pow(double(k), power)));
  return kernel;
}

}  // namespace

// Per channel, the first pass runs along the axis whose powers are fewer, and its
// results are shared by the second pass: a and b first vertically, c first
// horizontally, 15 + 17 + 15 = 47 correlations (fig. 2.4).
struct SceneTensorMoments::ChannelPlan {
  bool vertical_first = true;
  std::vector<FoldedKernel> first_kernels;
  std::vector<const FoldedKernel*> first_pointers;
  // Per first-pass kernel: the moments it feeds, and their second-pass kernels.
  std::vector<std::vector<int>> groups;
  std::vector<std::vector<FoldedKernel>> second_kernels;
  std::vector<std::vector<const FoldedKernel*>> second_pointers;
  TileChannel tile;  // the same moments for compute_tile
  // Buffers reused between calls.
  cv::Mat first_pass;
  std::vector<float> scratch, zero, padded, phases;
  std::vector<const float*> taps;
  std::vector<float*> outputs;
};

int SceneTensorWindow::radius() const { return gaussian_radius(sigma, 4.0); }

int SceneTensorMoments::index(int channel, int i, int j) {
  const auto& keys = moment_keys();
  const MomentKey key{channel, i, j};
  const auto it = std::lower_bound(keys.begin(), keys.end(), key);
  return it != keys.end() && *it == key ? int(it - keys.begin()) : -1;
}

SceneTensorMoments::SceneTensorMoments() = default;
SceneTensorMoments::~SceneTensorMoments() = default;
SceneTensorMoments::SceneTensorMoments(SceneTensorMoments&&) noexcept = default;
SceneTensorMoments& SceneTensorMoments::operator=(SceneTensorMoments&&) noexcept = default;

SceneTensorMoments::SceneTensorMoments(const SceneTensorWindow& window)
    : window_(window), terms_(assembly_terms(window.x0, window.l0)) {
  // (x0^2 + x1^2 + x2^2) (a x1^2 + 2 b x1 x2 + c x2^2 + l0^2 (a + c)), term by term.
  const double x0 = window.x0 * window.x0, l0 = window.l0 * window.l0;
  const struct {
    int channel, i, j;
    double coefficient;
  } bound[] = {{0, 0, 0, x0 * l0}, {2, 0, 0, x0 * l0}, {0, 2, 0, l0 + x0}, {0, 0, 2, l0}, {2, 2, 0, l0},
               {2, 0, 2, l0 + x0}, {1, 1, 1, 2 * x0}, {0, 4, 0, 1}, {0, 2, 2, 1},   {1, 3, 1, 2},
               {1, 1, 3, 2},      {2, 2, 2, 1},      {2, 0, 4, 1}};
  for (const auto& term : bound) norm_bound_terms_.push_back({index(term.channel, term.i, term.j), term.coefficient});
  if (!(window.sigma > 0.0)) throw std::invalid_argument("SceneTensorMoments: window sigma must be positive");
  if (int(moment_keys().size()) != kCount) throw std::logic_error("SceneTensorMoments: table 2.2 has 37 moments");
}

SceneTensorMoments::SceneTensorMoments(const cv::Mat& orientation_tensor, const SceneTensorWindow& window)
    : SceneTensorMoments(window) {
  if (orientation_tensor.empty() || orientation_tensor.type() != CV_32FC3)
    throw std::invalid_argument("SceneTensorMoments: the orientation tensor must be a non-empty CV_32FC3 image");
  std::array<cv::Mat, 3> planes;
  cv::split(orientation_tensor, planes.data());
  compute_rows(planes, cv::Range(0, orientation_tensor.rows));
}

void SceneTensorMoments::compute_tile(const std::array<cv::Mat, 3>& planes, cv::Rect region) {
  const int radius = window_.radius();
  const int image_rows = planes[0].rows, image_cols = planes[0].cols;
  const int patch_rows = region.height + 2 * radius;
  tile_patch_.resize(std::size_t(patch_rows * kTileLanes));
  const int column_begin = std::max(0, region.x - radius);
  const int column_end = std::min(image_cols, region.x + region.width + radius);
  const auto* vertical = reinterpret_cast<const float(*)[kTileLanes]>(tile_vertical_.data());
  const float(*horizontal[kTilePowers])[kTileLanes];
  for (int p = 0; p < kTilePowers; ++p)
    horizontal[p] = reinterpret_cast<const float(*)[kTileLanes]>(tile_horizontal_.data() + p * kTileLanes * kTileLanes);
  for (int channel = 0; channel < 3; ++channel) {
    // The zero-padded patch: zero outside the image.
    std::fill(tile_patch_.begin(), tile_patch_.end(), 0.0f);
    for (int r = 0; r < patch_rows; ++r) {
      const int y = region.y - radius + r;
      if (y < 0 || y >= image_rows) continue;
      const float* source = planes[std::size_t(channel)].ptr<float>(y);
      std::copy(source + column_begin, source + column_end,
                tile_patch_.data() + r * kTileLanes + column_begin - (region.x - radius));
    }
    compute_tile_channel(tile_patch_.data(), region.height, region.width, radius,
                         plans_[std::size_t(channel)]->tile, vertical, horizontal, images_);
  }
  correlations_ = tile_correlations_;
}

void SceneTensorMoments::compute_rows(const std::array<cv::Mat, 3>& planes, cv::Range rows) {
  if (planes[0].empty()) throw std::invalid_argument("SceneTensorMoments: the tensor planes must be non-empty CV_32F images of one size");
  if (rows.start < 0 || rows.end > planes[0].rows || rows.start >= rows.end)
    throw std::invalid_argument("SceneTensorMoments: row range outside the image");
  compute(planes, cv::Rect(0, rows.start, planes[0].cols, rows.size()), 1);
}

void SceneTensorMoments::plan() {
  const int radius = window_.radius();
  const cv::Mat gauss = gaussian_kernel(window_.sigma, radius);
  const auto& keys = moment_keys();
  plans_.clear();
  // Tile weights: vertical g(v) v^p, and per output column q the row weights.
  tile_vertical_.assign(std::size_t(kTilePowers * kTileLanes), 0.0f);
  tile_horizontal_.assign(std::size_t(kTilePowers * kTileLanes * kTileLanes), 0.0f);
  for (int p = 0; p < kTilePowers; ++p)
    for (int v = -radius; v <= radius && 2 * radius < kTileLanes; ++v) {
      const float w = float(gauss.at<float>(v + radius) * std::pow(double(v), p));
      tile_vertical_[std::size_t(p * kTileLanes + v + radius)] = w;
      for (int q = 0; q + 2 * radius < kTileLanes; ++q)
        tile_horizontal_[std::size_t((p * kTileLanes + q) * kTileLanes + q + radius + v)] = w;
    }
  for (int channel = 0; channel < 3; ++channel) {
    auto plan = std::make_unique<ChannelPlan>();
    std::set<int> powers_i, powers_j;
    for (const MomentKey& key : keys)
      if (key.channel == channel) {
        powers_i.insert(key.i);
        powers_j.insert(key.j);
      }
    plan->vertical_first = powers_j.size() <= powers_i.size();
    for (const int power : plan->vertical_first ? powers_j : powers_i) {
      plan->first_kernels.push_back(folded_kernel(gauss, power));
      plan->groups.emplace_back();
      plan->second_kernels.emplace_back();
      for (std::size_t n = 0; n < keys.size(); ++n)
        if (keys[n].channel == channel && (plan->vertical_first ? keys[n].j : keys[n].i) == power) {
          plan->groups.back().push_back(int(n));
          plan->second_kernels.back().push_back(folded_kernel(gauss, plan->vertical_first ? keys[n].i : keys[n].j));
        }
    }
    for (const FoldedKernel& k : plan->first_kernels) plan->first_pointers.push_back(&k);
    for (const auto& group : plan->second_kernels) {
      plan->second_pointers.emplace_back();
      for (const FoldedKernel& k : group) plan->second_pointers.back().push_back(&k);
    }
    for (int j = 0; j < kTilePowers; ++j)
      for (std::size_t n = 0; n < keys.size(); ++n)
        if (keys[n].channel == channel && keys[n].j == j) {
          plan->tile.powers_j.push_back(j);
          break;
        }
    for (std::size_t n = 0; n < keys.size(); ++n)
      if (keys[n].channel == channel) {
        const auto slot = std::find(plan->tile.powers_j.begin(), plan->tile.powers_j.end(), keys[n].j);
        plan->tile.moments.push_back({int(n), keys[n].i, int(slot - plan->tile.powers_j.begin())});
      }
    plan->scratch.assign(std::size_t((2 * radius + 1) * kBlock), 0.0f);
    plan->taps.resize(std::size_t(2 * radius + 1));
    plans_.push_back(std::move(plan));
  }
  // The 1D passes of one compute(): rows, grids (47) and tiles (per channel one
  // vertical pass per x2 power, 3 + 4 + 5, then one row pass per moment).
  grid_correlations_ = 0;
  tile_correlations_ = kCount;
  for (const auto& plan : plans_) {
    grid_correlations_ += int(plan->first_kernels.size());
    for (const auto& group : plan->groups) grid_correlations_ += int(group.size());
    tile_correlations_ += int(plan->tile.powers_j.size());
  }
}

void SceneTensorMoments::compute(const std::array<cv::Mat, 3>& planes, cv::Rect region, int step) {
  for (const cv::Mat& plane : planes)
    if (plane.empty() || plane.type() != CV_32F || plane.size() != planes[0].size())
      throw std::invalid_argument("SceneTensorMoments: the tensor planes must be non-empty CV_32F images of one size");
  const int image_rows = planes[0].rows, image_cols = planes[0].cols;
  if (step < 1) throw std::invalid_argument("SceneTensorMoments: the grid step must be at least 1");
  if (region.empty() || (region & cv::Rect(0, 0, image_cols, image_rows)) != region)
    throw std::invalid_argument("SceneTensorMoments: region outside the image");
  if (plans_.empty()) plan();
  const cv::Size size((region.width + step - 1) / step, (region.height + step - 1) / step);
  if (size != size_ || storage_.empty()) {
    size_ = size;
    // Rows padded with zeros to a multiple of kRowPadding floats (and one more row),
    // so that blocks of pixels can be read whole at a row's end.
    const int padded = (size_.width + kRowPadding - 1) / kRowPadding * kRowPadding;
    storage_.create(size_.height * kCount + 1, padded, CV_32F);
    storage_.setTo(cv::Scalar::all(0));
    for (int n = 0; n < kCount; ++n)
      images_[std::size_t(n)] =
          cv::Mat(size_.height, size_.width, CV_32F, storage_.ptr<float>(n), storage_.step[0] * kCount);
  }
  origin_ = region.tl();
  step_ = step;
  const int radius = window_.radius();
  if (step == 1 && region.width + 2 * radius <= kTileLanes) {
    compute_tile(planes, region);
    return;
  }
  // Grid pixel (i, j) is image pixel (x_first + step i, y_first + step j).
  const int x_first = region.x, y_first = region.y;
  const int x_last = x_first + step * (size_.width - 1), y_last = y_first + step * (size_.height - 1);
  // A padded row spans the image columns [x_first - radius, x_last + radius], zero
  // outside the image (structure ends at the border; reflection would invent lines).
  const int padded_width = x_last - x_first + 1 + 2 * radius;
  const int column_begin = std::max(0, x_first - radius), column_end = std::min(image_cols, x_last + radius + 1);
  const int padded_offset = column_begin - (x_first - radius);
  const cv::Range reach(std::max(0, y_first - radius), std::min(image_rows, y_last + radius + 1));
  const int phase_width = (padded_width + step - 1) / step;

  // The channels are independent: OpenCV's thread pool may run them at once.
  parallel_for(cv::Range(0, 3), [&](const cv::Range& range) {
    for (int channel = range.start; channel < range.end; ++channel) {
      ChannelPlan& plan = *plans_[std::size_t(channel)];
      const int first_count = int(plan.first_kernels.size());
      const cv::Mat& plane = planes[std::size_t(channel)];
      // Read only (the taps of rows outside the image): grown, never rewritten.
      if (plan.zero.size() < std::size_t(std::max(padded_width, image_cols)))
        plan.zero.assign(std::size_t(std::max(padded_width, image_cols)), 0.0f);
      plan.padded.resize(std::size_t(padded_width));
      plan.phases.resize(std::size_t(step * phase_width));
      std::vector<const float*>& taps = plan.taps;
      std::vector<float*>& outputs = plan.outputs;
      // Taps of a correlation along a padded row, for the outputs at the grid columns:
      // the output i needs row[step i + radius + k]; with step > 1 the row is first
      // split into its step phases, so that the taps are contiguous again.
      auto horizontal_taps = [&](const float* row) {
        if (step == 1) {
          for (int k = -radius; k <= radius; ++k) taps[std::size_t(k + radius)] = row + radius + k;
          return;
        }
        float* phases = plan.phases.data();
        if (step == 2) {
          float* even = phases;
          float* odd = phases + phase_width;
          for (int u = 0; u < padded_width / 2; ++u) {
            even[u] = row[2 * u];
            odd[u] = row[2 * u + 1];
          }
          if (padded_width % 2) even[padded_width / 2] = row[padded_width - 1];
        } else {
          for (int phase = 0; phase < step; ++phase)
            for (int u = phase, at = 0; u < padded_width; u += step, ++at) phases[phase * phase_width + at] = row[u];
        }
        for (int k = -radius; k <= radius; ++k) {
          const int t = radius + k;
          taps[std::size_t(k + radius)] = plan.phases.data() + (t % step) * phase_width + t / step;
        }
      };
      auto second_pass = [&](int f, int grid_row) {
        outputs.clear();
        for (const int n : plan.groups[std::size_t(f)]) outputs.push_back(images_[std::size_t(n)].ptr<float>(grid_row));
        correlate_folded(taps.data(), radius, size_.width, plan.second_pointers[std::size_t(f)].data(), outputs.data(),
                         int(outputs.size()), plan.scratch.data());
      };
      if (plan.vertical_first) {
        // Per grid row: the vertical passes into padded rows of `first_pass`, then the
        // horizontal passes of each into the moments.
        plan.first_pass.create(first_count, padded_width, CV_32F);
        for (int f = 0; f < first_count; ++f) {
          float* row = plan.first_pass.ptr<float>(f);
          std::fill(row, row + padded_offset, 0.0f);
          std::fill(row + padded_offset + (column_end - column_begin), row + padded_width, 0.0f);
        }
        for (int j = 0; j < size_.height; ++j) {
          const int y = y_first + step * j;
          for (int k = -radius; k <= radius; ++k) {
            const int source = y + k;
            taps[std::size_t(k + radius)] =
                source >= 0 && source < image_rows ? plane.ptr<float>(source) + column_begin : plan.zero.data();
          }
          outputs.clear();
          for (int f = 0; f < first_count; ++f) outputs.push_back(plan.first_pass.ptr<float>(f) + padded_offset);
          correlate_folded(taps.data(), radius, column_end - column_begin, plan.first_pointers.data(), outputs.data(),
                           first_count, plan.scratch.data());
          for (int f = 0; f < first_count; ++f) {
            horizontal_taps(plan.first_pass.ptr<float>(f));
            second_pass(f, j);
          }
        }
      } else {
        // The horizontal passes of every row in reach, as first_count blocks of rows
        // in `first_pass`, then the vertical passes of each into the moments.
        const int reach_rows = reach.size();
        plan.first_pass.create(first_count * reach_rows, size_.width, CV_32F);
        std::fill(plan.padded.begin(), plan.padded.end(), 0.0f);
        for (int y = reach.start; y < reach.end; ++y) {
          const float* source = plane.ptr<float>(y);
          std::copy(source + column_begin, source + column_end, plan.padded.begin() + padded_offset);
          horizontal_taps(plan.padded.data());
          outputs.clear();
          for (int f = 0; f < first_count; ++f)
            outputs.push_back(plan.first_pass.ptr<float>(f * reach_rows + y - reach.start));
          correlate_folded(taps.data(), radius, size_.width, plan.first_pointers.data(), outputs.data(), first_count,
                           plan.scratch.data());
        }
        for (int j = 0; j < size_.height; ++j) {
          const int y = y_first + step * j;
          for (int f = 0; f < first_count; ++f) {
            for (int k = -radius; k <= radius; ++k) {
              const int source = y + k;
              taps[std::size_t(k + radius)] = source >= reach.start && source < reach.end
                                                  ? plan.first_pass.ptr<float>(f * reach_rows + source - reach.start)
                                                  : plan.zero.data();
            }
            second_pass(f, j);
          }
        }
      }
    }
  });
  correlations_ = grid_correlations_;
}

CompactSceneTensor SceneTensorMoments::compact_at(int x, int y) const {
  float values[kCount];
  for (int n = 0; n < kCount; ++n) values[n] = images_[std::size_t(n)].at<float>(y, x);
  return compact_from(values);
}

CompactSceneTensor SceneTensorMoments::compact_from(const float* moments) const {
  CompactSceneTensor m = CompactSceneTensor::Zero();
  for (const AssemblyTerm& t : terms_) m(t.row, t.column) += t.coefficient * double(moments[t.moment]);
  return m;
}

double SceneTensorMoments::norm_bound_at(int x, int y) const {
  double sum = 0.0;
  for (const NormBoundTerm& t : norm_bound_terms_) sum += t.coefficient * double(images_[std::size_t(t.moment)].at<float>(y, x));
  return sum;
}

SceneTensorMatrix SceneTensorMoments::at(int x, int y) const { return full_scene_tensor(compact_at(x, y)); }

SceneTensorMatrix scene_tensor_direct(const cv::Mat& orientation_tensor, cv::Point pixel,
                                      const SceneTensorWindow& window) {
  if (orientation_tensor.empty() || orientation_tensor.type() != CV_32FC3)
    throw std::invalid_argument("scene_tensor_direct: the orientation tensor must be a non-empty CV_32FC3 image");
  const int radius = window.radius();
  const cv::Mat gauss = gaussian_kernel(window.sigma, radius);
  SceneTensorMatrix s22 = SceneTensorMatrix::Zero();
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const cv::Point q(pixel.x + dx, pixel.y + dy);
      if (q.x < 0 || q.y < 0 || q.x >= orientation_tensor.cols || q.y >= orientation_tensor.rows) continue;
      const double g = double(gauss.at<float>(dy + radius)) * double(gauss.at<float>(dx + radius));
      const cv::Vec3f abc = orientation_tensor.at<cv::Vec3f>(q);
      Eigen::Matrix2d t;
      t << abc[0], abc[1], abc[1], abc[2];
      const Eigen::Vector3d xh(window.x0, dx, dy);
      Eigen::Matrix<double, 3, 2> k;
      k << -dx, -dy, window.l0, 0, 0, window.l0;
      const Eigen::Matrix3d s20 = xh * xh.transpose();
      const Eigen::Matrix3d s02 = k * t * k.transpose();
      Eigen::Matrix<double, 9, 1> v20, v02;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          v20(3 * i + j) = s20(i, j);
          v02(3 * i + j) = s02(i, j);
        }
      s22 += g * v20 * v02.transpose();
    }
  return s22;
}

CompactSceneTensor compact_scene_tensor(const SceneTensorMatrix& tensor) {
  CompactSceneTensor compact;
  for (int r = 0; r < 6; ++r)
    for (int s = 0; s < 6; ++s)
      compact(r, s) = compact_weight(r) * compact_weight(s) *
                      tensor(3 * kCompactRow[r] + kCompactColumn[r], 3 * kCompactRow[s] + kCompactColumn[s]);
  return compact;
}

SceneTensorMatrix full_scene_tensor(const CompactSceneTensor& compact) {
  SceneTensorMatrix full;
  for (int r = 0; r < 6; ++r)
    for (int s = 0; s < 6; ++s) {
      const double value = compact(r, s) / (compact_weight(r) * compact_weight(s));
      const int i = kCompactRow[r], j = kCompactColumn[r], k = kCompactRow[s], l = kCompactColumn[s];
      full(3 * i + j, 3 * k + l) = value;
      full(3 * j + i, 3 * k + l) = value;
      full(3 * i + j, 3 * l + k) = value;
      full(3 * j + i, 3 * l + k) = value;
    }
  return full;
}

RankMeasure rank_measure(double s1, double s2, double s3) {
  const double t = s1 + s2 + s3, d = s1 * s2 * s3, q = s1 * s2 + s2 * s3 + s3 * s1;
  const double denominator = 3 * d - 3 * q * t + t * t * t;  // = s1^3 + s2^3 + s3^3
  if (!(denominator > 0.0)) return {};
  RankMeasure c;
  c.c2 = (-9 * d + q * t) / denominator;
  c.c3 = 3 * d / denominator;
  c.c1 = (9 * d - 4 * q * t + t * t * t) / denominator;
  return c;
}

}  // namespace visatec::features
