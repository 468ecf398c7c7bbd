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
// vertical one); `weights[n]` holds w_n(0..radius). `scratch` has 2 radius kBlock floats.
struct FoldedKernel {
  std::vector<float> half;  // w(0), ..., w(radius)
  bool odd = false;
};
constexpr int kBlock = 64;
using Lanes = float __attribute__((vector_size(32)));
constexpr int kLaneGroups = kBlock / 8;
// Eight floats at any float-aligned address (GCC vector extension, an unaligned load or store).
using UnalignedLanes = float __attribute__((vector_size(32), aligned(4)));

__attribute__((target_clones("arch=x86-64-v3", "default"))) void correlate_folded(const float* const* taps, int radius,
                                                                                  int count,
                                                                                  const FoldedKernel* const* kernels,
                                                                                  float* const* out, int outputs,
                                                                                  float* scratch) {
  float* sums = scratch;  // [radius][kBlock]
  float* differences = scratch + radius * kBlock;
  for (int x0 = 0; x0 < count; x0 += kBlock) {
    const int width = std::min(kBlock, count - x0);
    for (int k = 1; k <= radius; ++k) {
      const float* __restrict plus = taps[radius + k] + x0;
      const float* __restrict minus = taps[radius - k] + x0;
      float* __restrict s = sums + (k - 1) * kBlock;
      float* __restrict d = differences + (k - 1) * kBlock;
      for (int x = 0; x < width; ++x) {
        s[x] = plus[x] + minus[x];
        d[x] = plus[x] - minus[x];
      }
    }
    const float* __restrict centre = taps[radius] + x0;
    for (int n = 0; n < outputs; ++n) {
      const FoldedKernel& kernel = *kernels[n];
      const float* folded = kernel.odd ? differences : sums;
      float* __restrict o = out[n] + x0;
      if (width == kBlock) {
        // Eight accumulators of eight lanes, kept in registers over the taps.
        Lanes acc[kLaneGroups];
        for (int v = 0; v < kLaneGroups; ++v)
          acc[v] = kernel.half[0] * *reinterpret_cast<const UnalignedLanes*>(centre + 8 * v);
        for (int k = 1; k <= radius; ++k) {
          const float w = kernel.half[std::size_t(k)];
          const float* f = folded + (k - 1) * kBlock;
          for (int v = 0; v < kLaneGroups; ++v) acc[v] += w * *reinterpret_cast<const UnalignedLanes*>(f + 8 * v);
        }
        for (int v = 0; v < kLaneGroups; ++v) *reinterpret_cast<UnalignedLanes*>(o + 8 * v) = acc[v];
      } else {
        for (int x = 0; x < width; ++x) {
          float sum = kernel.half[0] * centre[x];
          for (int k = 1; k <= radius; ++k) sum += kernel.half[std::size_t(k)] * folded[(k - 1) * kBlock + x];
          o[x] = sum;
        }
      }
    }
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

int SceneTensorWindow::radius() const { return gaussian_radius(sigma, 4.0); }

int SceneTensorMoments::index(int channel, int i, int j) {
  const auto& keys = moment_keys();
  const MomentKey key{channel, i, j};
  const auto it = std::lower_bound(keys.begin(), keys.end(), key);
  return it != keys.end() && *it == key ? int(it - keys.begin()) : -1;
}

SceneTensorMoments::SceneTensorMoments(const SceneTensorWindow& window)
    : window_(window), terms_(assembly_terms(window.x0, window.l0)) {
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

void SceneTensorMoments::compute_rows(const std::array<cv::Mat, 3>& planes, cv::Range rows) {
  for (const cv::Mat& plane : planes)
    if (plane.empty() || plane.type() != CV_32F || plane.size() != planes[0].size())
      throw std::invalid_argument("SceneTensorMoments: the tensor planes must be non-empty CV_32F images of one size");
  const int image_rows = planes[0].rows, cols = planes[0].cols;
  if (rows.start < 0 || rows.end > image_rows || rows.start >= rows.end)
    throw std::invalid_argument("SceneTensorMoments: row range outside the image");
  const cv::Size size(cols, rows.size());
  if (size != size_ || storage_.empty()) {
    size_ = size;
    storage_.create(size_.height * kCount, size_.width, CV_32F);
    for (int n = 0; n < kCount; ++n)
      images_[std::size_t(n)] =
          cv::Mat(size_.height, size_.width, CV_32F, storage_.ptr<float>(n), storage_.step[0] * kCount);
  }
  const int radius = window_.radius();
  const cv::Mat gauss = gaussian_kernel(window_.sigma, radius);
  // Rows the first horizontal pass needs: the strip and the window's reach (zero beyond the image).
  const cv::Range reach(std::max(0, rows.start - radius), std::min(image_rows, rows.end + radius));
  // Per channel, the first pass runs along the axis whose powers are fewer, and its
  // results are shared by the second pass: a and b first vertically, c first
  // horizontally, 15 + 17 + 15 = 47 correlations (fig. 2.4).
  const auto& keys = moment_keys();
  // The channels are independent: OpenCV's thread pool may run them at once.
  std::array<int, 3> counts{};
  cv::parallel_for_(cv::Range(0, 3), [&](const cv::Range& range) {
    for (int channel = range.start; channel < range.end; ++channel) {
      std::vector<std::size_t> members;
      std::set<int> powers_i, powers_j;
      for (std::size_t n = 0; n < keys.size(); ++n)
        if (keys[n].channel == channel) {
          members.push_back(n);
          powers_i.insert(keys[n].i);
          powers_j.insert(keys[n].j);
        }
      const bool vertical_first = powers_j.size() <= powers_i.size();
      const std::set<int>& first_powers = vertical_first ? powers_j : powers_i;
      // Per first-pass power: its kernel, and the moments (with their second-pass kernels) it feeds.
      std::vector<FoldedKernel> first_kernels;
      std::vector<std::vector<std::size_t>> groups;
      std::vector<std::vector<FoldedKernel>> second_kernels;
      for (const int power : first_powers) {
        first_kernels.push_back(folded_kernel(gauss, power));
        groups.emplace_back();
        second_kernels.emplace_back();
        for (std::size_t n : members)
          if ((vertical_first ? keys[n].j : keys[n].i) == power) {
            groups.back().push_back(n);
            second_kernels.back().push_back(folded_kernel(gauss, vertical_first ? keys[n].i : keys[n].j));
          }
        counts[std::size_t(channel)] += 1 + int(groups.back().size());
      }
      const int first_count = int(first_kernels.size());
      std::vector<const FoldedKernel*> first_pointers;
      for (const FoldedKernel& k : first_kernels) first_pointers.push_back(&k);
      std::vector<float> scratch(std::size_t(2 * radius * kBlock));
      std::vector<float> zero(std::size_t(cols + 2 * radius), 0.0f);
      // Zero-padded copy of one row, for horizontal passes.
      std::vector<float> padded(std::size_t(cols + 2 * radius), 0.0f);
      std::vector<const float*> taps(std::size_t(2 * radius + 1));
      auto horizontal_taps = [&](const float* row) {
        std::copy(row, row + cols, padded.begin() + radius);
        for (int k = -radius; k <= radius; ++k) taps[std::size_t(k + radius)] = padded.data() + radius + k;
      };
      const cv::Mat& plane = planes[std::size_t(channel)];
      cv::Mat& first_pass = first_pass_[std::size_t(channel)];
      std::vector<float*> outputs;
      std::vector<const FoldedKernel*> kernels;
      if (vertical_first) {
        // Per row: the first (vertical) passes into rows of `first_pass`, then the
        // horizontal passes of each into the moments.
        first_pass.create(first_count, cols, CV_32F);
        for (int y = rows.start; y < rows.end; ++y) {
          for (int k = -radius; k <= radius; ++k) {
            const int source = y + k;
            taps[std::size_t(k + radius)] = source >= 0 && source < image_rows ? plane.ptr<float>(source) : zero.data();
          }
          outputs.clear();
          for (int f = 0; f < first_count; ++f) outputs.push_back(first_pass.ptr<float>(f));
          correlate_folded(taps.data(), radius, cols, first_pointers.data(), outputs.data(), first_count,
                           scratch.data());
          for (int f = 0; f < first_count; ++f) {
            horizontal_taps(first_pass.ptr<float>(f));
            outputs.clear();
            kernels.clear();
            for (std::size_t g = 0; g < groups[std::size_t(f)].size(); ++g) {
              outputs.push_back(images_[groups[std::size_t(f)][g]].ptr<float>(y - rows.start));
              kernels.push_back(&second_kernels[std::size_t(f)][g]);
            }
            correlate_folded(taps.data(), radius, cols, kernels.data(), outputs.data(), int(outputs.size()),
                             scratch.data());
          }
        }
      } else {
        // The first (horizontal) passes of every row in reach, as first_count blocks of
        // rows in `first_pass`, then the vertical passes of each into the moments.
        const int reach_rows = reach.size();
        first_pass.create(first_count * reach_rows, cols, CV_32F);
        for (int y = reach.start; y < reach.end; ++y) {
          horizontal_taps(plane.ptr<float>(y));
          outputs.clear();
          for (int f = 0; f < first_count; ++f)
            outputs.push_back(first_pass.ptr<float>(f * reach_rows + y - reach.start));
          correlate_folded(taps.data(), radius, cols, first_pointers.data(), outputs.data(), first_count,
                           scratch.data());
        }
        for (int y = rows.start; y < rows.end; ++y)
          for (int f = 0; f < first_count; ++f) {
            for (int k = -radius; k <= radius; ++k) {
              const int source = y + k;
              taps[std::size_t(k + radius)] = source >= reach.start && source < reach.end
                                                  ? first_pass.ptr<float>(f * reach_rows + source - reach.start)
                                                  : zero.data();
            }
            outputs.clear();
            kernels.clear();
            for (std::size_t g = 0; g < groups[std::size_t(f)].size(); ++g) {
              outputs.push_back(images_[groups[std::size_t(f)][g]].ptr<float>(y - rows.start));
              kernels.push_back(&second_kernels[std::size_t(f)][g]);
            }
            correlate_folded(taps.data(), radius, cols, kernels.data(), outputs.data(), int(outputs.size()),
                             scratch.data());
          }
      }
    }
  });
  correlations_ = counts[0] + counts[1] + counts[2];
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
