// S22 by the separable correlator (seed 2.1.3) and by the direct sum (eq. 2.12).
#include "visatec/features/scene_tensor.hpp"

#include <algorithm>
#include <cmath>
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

// Correlation kernel g(x) x^power on [-radius, radius].
std::vector<float> moment_kernel(const cv::Mat& gauss, int power) {
  const int radius = gauss.rows / 2;
  std::vector<float> kernel(std::size_t(gauss.rows));
  for (int k = -radius; k <= radius; ++k)
    kernel[std::size_t(k + radius)] = float(gauss.at<float>(k + radius) * std::pow(double(k), power));
  return kernel;
}

// out(y, x) = sum_k w[k] in(y + k, x), zero outside (cv::filter2D correlates, and
// its vectorised 1D paths beat hand-written loops by about 2x).
void correlate_vertical(const cv::Mat& in, const std::vector<float>& w, cv::Mat& out) {
  const cv::Mat kernel(int(w.size()), 1, CV_32F, const_cast<float*>(w.data()));
  cv::filter2D(in, out, CV_32F, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_CONSTANT);
}
// out(y, x) = sum_k w[k] in(y, x + k), zero outside.
void correlate_horizontal(const cv::Mat& in, const std::vector<float>& w, cv::Mat& out) {
  const cv::Mat kernel(1, int(w.size()), CV_32F, const_cast<float*>(w.data()));
  cv::filter2D(in, out, CV_32F, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_CONSTANT);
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
  // Rows the first horizontal pass needs: the strip and the window's reach (cv::filter2D
  // reads the rows of a sub-matrix's parent beyond the sub-matrix, zero beyond the image).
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
      cv::Mat& first_pass = first_pass_[std::size_t(channel)];
      for (const int power : vertical_first ? powers_j : powers_i) {
        std::vector<std::size_t> group;
        for (std::size_t n : members)
          if ((vertical_first ? keys[n].j : keys[n].i) == power) group.push_back(n);
        if (vertical_first) {
          correlate_vertical(planes[std::size_t(channel)].rowRange(rows), moment_kernel(gauss, power), first_pass);
          for (std::size_t n : group) correlate_horizontal(first_pass, moment_kernel(gauss, keys[n].i), images_[n]);
        } else {
          correlate_horizontal(planes[std::size_t(channel)].rowRange(reach), moment_kernel(gauss, power), first_pass);
          const cv::Mat strip = first_pass.rowRange(rows.start - reach.start, rows.end - reach.start);
          for (std::size_t n : group) correlate_vertical(strip, moment_kernel(gauss, keys[n].j), images_[n]);
        }
        counts[std::size_t(channel)] += 1 + int(group.size());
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
