// Second-level features from S22 (seed 2.1.4, 2.1.5): rank measure, peaks of
// c2 * |S22|, the two lines of each peak and their crossing.
#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>
#include <tuple>
#include <cstring>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "visatec/features/scene_tensor.hpp"

namespace visatec::features {
namespace {

const double kSqrt2 = std::sqrt(2.0);

// Symmetric 3x3 matrix from a vector in the compact basis (off-diagonals times sqrt 2).
Eigen::Matrix3d symmetric_from_compact(const Eigen::Matrix<double, 6, 1>& v) {
  Eigen::Matrix3d m;
  m << v(0), v(1) / kSqrt2, v(2) / kSqrt2, v(1) / kSqrt2, v(3), v(4) / kSqrt2, v(2) / kSqrt2, v(4) / kSqrt2, v(5);
  return m;
}
Eigen::Matrix<double, 6, 1> compact_from_symmetric(const Eigen::Matrix3d& m) {
  Eigen::Matrix<double, 6, 1> v;
  v << m(0, 0), kSqrt2 * m(0, 1), kSqrt2 * m(0, 2), m(1, 1), kSqrt2 * m(1, 2), m(2, 2);
  return v;
}

constexpr int kChunk = 16;

// value = max(value, candidate), for several threads.
void atomic_max(std::atomic<double>& value, double candidate) {
  double current = value.load();
  while (candidate > current && !value.compare_exchange_weak(current, candidate)) {
  }
}

// Sixteen floats as two AVX registers (GCC vector extension); the unaligned variant
// loads from any float address.
using Lanes = float __attribute__((vector_size(32)));
using UnalignedLanes = float __attribute__((vector_size(32), aligned(4)));

// S22 of a block of kChunk pixels of one row (from x0), entry by entry: the 60
// products of table 2.2, each entry's terms (consecutive in `terms`) summed in
// registers. The moment rows are read whole (SceneTensorMoments pads them to
// kRowPadding floats with zeros).
static_assert(kChunk == SceneTensorMoments::kRowPadding, "blocks are read whole from padded rows");
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void assemble_block(
    const std::vector<SceneTensorMoments::AssemblyTerm>& terms, const float* const* moment_rows, int x0,
    float block[36][kChunk]) {
  static_assert(kChunk == 16, "two lanes of eight floats");
  bool written[36] = {};
  Lanes low = {}, high = {};
  int entry = -1;
  auto store = [&] {
    *reinterpret_cast<UnalignedLanes*>(block[entry]) = low;
    *reinterpret_cast<UnalignedLanes*>(block[entry] + 8) = high;
    written[entry] = true;
  };
  for (const SceneTensorMoments::AssemblyTerm& t : terms) {
    const int e = t.row * 6 + t.column;
    if (e != entry) {
      if (entry >= 0) store();
      low = Lanes{};
      high = Lanes{};
      entry = e;
    }
    const float c = float(t.coefficient);
    const float* m = moment_rows[t.moment] + x0;
    low += c * *reinterpret_cast<const UnalignedLanes*>(m);
    high += c * *reinterpret_cast<const UnalignedLanes*>(m + 8);
  }
  if (entry >= 0) store();
  for (int e = 0; e < 36; ++e)
    if (!written[e]) std::fill(block[e], block[e] + kChunk, 0.0f);
}

// |S22| and an upper bound of the response c2 |S22| for one row. With
// p1 = |M|^2 = sum lambda and p2 = |M M^T|^2 = sum lambda^2 (lambda = sigma^2),
// lambda1 >= p2 / p1, so r = sqrt(p1^2 / p2 - 1) >= sigma2 / sigma1 >= sigma3 / sigma1.
// Over sigma3 / sigma1 in [0, rho], c2 of eq. 2.16 (sigma1 = 1, sigma2 = rho) is largest
// at an end: rho / (1 - rho + rho^2) for sigma3 = 0, 2 rho (1 - rho)^2 / (1 + 2 rho^3)
// for sigma3 = rho; the larger of the two increases with rho, so it bounds c2 at r.
// |S22| and the response bound of the `width` first pixels of an assembled block.
[[gnu::always_inline]] inline void block_norm_and_bound(const float block[36][kChunk], int width, float* norm,
                                                        float* bound) {
  float p1[kChunk] = {}, p2[kChunk] = {};
  for (int e = 0; e < 36; ++e)
    for (int x = 0; x < kChunk; ++x) p1[x] += block[e][x] * block[e][x];
  for (int i = 0; i < 6; ++i)
    for (int j = i; j < 6; ++j) {
      float product[kChunk] = {};
      for (int k = 0; k < 6; ++k)
        for (int x = 0; x < kChunk; ++x) product[x] += block[i * 6 + k][x] * block[j * 6 + k][x];
      const float weight = i == j ? 1.0f : 2.0f;
      for (int x = 0; x < kChunk; ++x) p2[x] += weight * product[x] * product[x];
    }
  for (int x = 0; x < width; ++x) {
    const float n = std::sqrt(p1[x]);
    // float rounding: a small margin on r keeps the bound safe.
    const float ratio = p2[x] > 0.0f ? p1[x] * p1[x] / p2[x] - 1.0f : 0.0f;
    const float r = std::min(1.0f, std::sqrt(std::max(ratio, 0.0f)) + 1e-3f);
    norm[x] = n;
    bound[x] = n * std::min(1.0f, 1e-4f + rank_measure_c2_bound(r));
  }
}

// |S22| and the response bound for one row. Blocks whose norm bound from 13 moments
// (SceneTensorMoments::norm_bound_terms) is below `skip_below` everywhere cannot
// reach the cut: their norm is left at zero and their bound is that norm bound.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void norm_and_bound(
    const std::vector<SceneTensorMoments::AssemblyTerm>& terms,
    const std::vector<SceneTensorMoments::NormBoundTerm>& norm_bound_terms, const float* const* moment_rows,
    int cols, float skip_below, float* norm_row, float* bound_row) {
  alignas(64) float block[36][kChunk];
  for (int x0 = 0; x0 < cols; x0 += kChunk) {
    const int width = std::min(kChunk, cols - x0);
    if (skip_below > 0.0f) {
      float cheap[kChunk] = {};
      for (const SceneTensorMoments::NormBoundTerm& t : norm_bound_terms) {
        const float c = float(t.coefficient);
        const float* m = moment_rows[t.moment] + x0;
        for (int x = 0; x < kChunk; ++x) cheap[x] += c * m[x];
      }
      bool below = true;  // false for NaN as well
      for (int x = 0; x < width; ++x) below = below && cheap[x] * 1.001f < skip_below;
      if (below) {
        for (int x = 0; x < width; ++x) norm_row[x0 + x] = 0.0f, bound_row[x0 + x] = cheap[x] * 1.001f;
        continue;
      }
    }
    assemble_block(terms, moment_rows, x0, block);
    block_norm_and_bound(block, width, norm_row + x0, bound_row + x0);
  }
}

// Pixels analysed at once, one per lane of a vector of doubles (GCC vector
// extension: one AVX-512 register, two AVX2 registers).
constexpr int kPixelLanes = 8;
using PixelDoubles = double __attribute__((vector_size(8 * kPixelLanes)));
using PixelMask = long long __attribute__((vector_size(8 * kPixelLanes)));

// The three largest singular values of up to kPixelLanes compact S22 at once, one per lane:
// block subspace iteration on N = M M^T with Rayleigh-Ritz, each lane warm-started
// from its own basis (the previous pixel's), much cheaper than a full 6x6 eigen
// decomposition per pixel. Where the third and fourth eigenvalues are close (a
// rank-two tensor) the third Ritz value lies between them, which changes c1, c2, c3
// by less than their gap.
// `m[e]` holds entry e of the four compact S22 (row-major 6x6), `basis[18]` the four
// bases (6x3 column-major, updated). A lane stops when the residual of its Ritz
// pairs, |N B - B H| (Frobenius), is at most 1e-7 |H|: every Ritz value is then
// within 1e-7 |H| of an eigenvalue (sigma_3 to about 3e-4 sigma_1, as the scalar
// form). `count` lanes are used; the singular values go to out[lane][0..2].
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void top_singular_values_lanes(const PixelDoubles m[36],
                                                                                           PixelDoubles basis[18],
                                                                                           int count,
                                                                                           double out[kPixelLanes][3]) {
  PixelDoubles n[36];
  for (int i = 0; i < 6; ++i)
    for (int j = i; j < 6; ++j) {
      PixelDoubles sum = m[i * 6] * m[j * 6];
      for (int k = 1; k < 6; ++k) sum += m[i * 6 + k] * m[j * 6 + k];
      n[i * 6 + j] = n[j * 6 + i] = sum;
    }
  const PixelDoubles trace = n[0] + n[7] + n[14] + n[21] + n[28] + n[35];
  PixelMask done = trace > 0.0 ? PixelMask{} : ~PixelMask{};
  for (int lane = count; lane < kPixelLanes; ++lane) done[lane] = -1;
  const PixelMask unused = done;
  PixelDoubles h[6] = {}, final_h[6] = {};
  for (int iteration = 0; iteration < 12; ++iteration) {
    PixelDoubles z[18];
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 6; ++i) {
        PixelDoubles sum = n[i * 6] * basis[c * 6];
        for (int k = 1; k < 6; ++k) sum += n[i * 6 + k] * basis[c * 6 + k];
        z[c * 6 + i] = sum;
      }
    int at = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) {
        PixelDoubles sum = basis[a * 6] * z[b * 6];
        for (int k = 1; k < 6; ++k) sum += basis[a * 6 + k] * z[b * 6 + k];
        h[at++] = sum;
      }
    // Residual R = Z - B H (H symmetric, entries h00 h01 h02 h11 h12 h22).
    const PixelDoubles* hc[3][3] = {{&h[0], &h[1], &h[2]}, {&h[1], &h[3], &h[4]}, {&h[2], &h[4], &h[5]}};
    PixelDoubles residual = {};
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 6; ++i) {
        const PixelDoubles r = z[c * 6 + i] - basis[i] * *hc[0][c] - basis[6 + i] * *hc[1][c] - basis[12 + i] * *hc[2][c];
        residual += r * r;
      }
    const PixelDoubles h_norm = h[0] * h[0] + h[3] * h[3] + h[5] * h[5] + 2.0 * (h[1] * h[1] + h[2] * h[2] + h[4] * h[4]);
    const PixelMask settled = residual <= 1e-14 * h_norm;
    const PixelMask newly = settled & ~done;
    for (int e = 0; e < 6; ++e) final_h[e] = newly ? h[e] : final_h[e];
    done |= settled;
    // Next basis: Z orthonormalised (modified Gram-Schmidt); a column that vanishes
    // (rank below three) is replaced by a unit vector orthogonal to the others.
    for (int c = 0; c < 3; ++c) {
      PixelDoubles* v = z + c * 6;
      for (int attempt = 0; attempt < 7; ++attempt) {
        for (int p = 0; p < c; ++p) {
          PixelDoubles dot = z[p * 6] * v[0];
          for (int k = 1; k < 6; ++k) dot += z[p * 6 + k] * v[k];
          for (int k = 0; k < 6; ++k) v[k] -= dot * z[p * 6 + k];
        }
        PixelDoubles norm = v[0] * v[0];
        for (int k = 1; k < 6; ++k) norm += v[k] * v[k];
        const PixelMask vanished = (norm <= 1e-24 * trace * trace) & ~unused;
        PixelDoubles root;
        for (int lane = 0; lane < kPixelLanes; ++lane) root[lane] = std::sqrt(norm[lane]);
        const PixelDoubles one = PixelDoubles{} + 1.0;
        const PixelDoubles scale = 1.0 / (vanished ? one : root);
        for (int k = 0; k < 6; ++k) v[k] *= scale;
        bool any = false;
        for (int lane = 0; lane < kPixelLanes; ++lane) any = any || vanished[lane];
        if (!any) break;
        for (int k = 0; k < 6; ++k) v[k] = vanished ? (k == attempt % 6 ? one : PixelDoubles{}) : v[k];
      }
    }
    for (int e = 0; e < 18; ++e) basis[e] = unused ? basis[e] : z[e];
    bool all = true;
    for (int lane = 0; lane < kPixelLanes; ++lane) all = all && done[lane];
    if (all) break;
  }
  for (int e = 0; e < 6; ++e) final_h[e] = done ? final_h[e] : h[e];  // no convergence: the last Ritz values
  // Eigenvalues of the 3x3 H, all lanes at once: cyclic Jacobi rotations. The basis
  // has nearly diagonalised H already and the convergence is quadratic: the features
  // of the benchmark and OpenCV's samples are the same with 2, 3 or 5 sweeps.
  constexpr int kJacobiSweeps = 3;
  PixelDoubles a[3][3] = {{final_h[0], final_h[1], final_h[2]},
                          {final_h[1], final_h[3], final_h[4]},
                          {final_h[2], final_h[4], final_h[5]}};
  const PixelDoubles zero{}, one = PixelDoubles{} + 1.0;
  for (int sweep = 0; sweep < kJacobiSweeps; ++sweep)
    for (const auto& [p, q] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
      const PixelDoubles apq = a[p][q];
      const auto rotate = apq != 0.0;
      const PixelDoubles theta = (a[q][q] - a[p][p]) / (2.0 * (rotate ? apq : one));
      PixelDoubles root;
      for (int lane = 0; lane < kPixelLanes; ++lane) root[lane] = std::sqrt(theta[lane] * theta[lane] + 1.0);
      const PixelDoubles magnitude = theta < 0.0 ? -theta : theta;
      PixelDoubles t = 1.0 / (magnitude + root);
      t = theta < 0.0 ? -t : t;
      t = rotate ? t : zero;
      PixelDoubles c;
      for (int lane = 0; lane < kPixelLanes; ++lane) c[lane] = 1.0 / std::sqrt(t[lane] * t[lane] + 1.0);
      const PixelDoubles sn = t * c;
      const int r = 3 - p - q;  // the third index
      const PixelDoubles arp = a[r][p], arq = a[r][q];
      a[p][p] = a[p][p] - t * apq;
      a[q][q] = a[q][q] + t * apq;
      a[p][q] = a[q][p] = zero;
      a[r][p] = a[p][r] = c * arp - sn * arq;
      a[r][q] = a[q][r] = sn * arp + c * arq;
    }
  for (int lane = 0; lane < count; ++lane) {
    if (!(trace[lane] > 0.0)) {
      out[lane][0] = out[lane][1] = out[lane][2] = 0.0;
      continue;
    }
    double values[3] = {a[0][0][lane], a[1][1][lane], a[2][2][lane]};
    std::sort(values, values + 3, std::greater<double>());
    for (int i = 0; i < 3; ++i) out[lane][i] = std::sqrt(std::max(0.0, values[i]));
  }
}

// Pixels waiting for their singular values, analysed kPixelLanes at a time.
struct PixelBatch {
  PixelDoubles m[36];
  PixelDoubles basis[18];
  int count = 0;
  PixelBatch() {
    for (int e = 0; e < 18; ++e) basis[e] = PixelDoubles{};
    for (int c = 0; c < 3; ++c) basis[c * 6 + c] = PixelDoubles{} + 1.0;
  }
  // Adds the pixel `offset` of an assembled block.
  void add(const float block[36][kChunk], int offset) {
    for (int e = 0; e < 36; ++e) m[e][count] = block[e][offset];
    ++count;
  }
  // Singular values of the pixels added, in order; empties the batch.
  void run(double out[kPixelLanes][3]) {
    top_singular_values_lanes(m, basis, count, out);
    count = 0;
  }
};

// Crossing of the two lines; false when they are parallel.
bool crossing_of(const std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing) {
  const cv::Vec2d& n0 = lines[0].normal;
  const cv::Vec2d& n1 = lines[1].normal;
  const double determinant = n0[0] * n1[1] - n0[1] * n1[0];
  if (std::abs(determinant) < 1e-9) return false;
  crossing = cv::Point2d((lines[0].distance * n1[1] - lines[1].distance * n0[1]) / determinant,
                         (n0[0] * lines[1].distance - n1[0] * lines[0].distance) / determinant);
  return true;
}

// Given the lines (normal, distance), S20_i of each by least squares from
// S22 = [S20_1 S20_2][S02_1 S02_2]^T, then k, m and C of eq. 2.7, and the direction
// from the crossing toward the centre of gravity.
bool segments_from_tensor(const CompactSceneTensor& tensor, const SceneTensorWindow& window, cv::Point2d offset,
                          std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing) {
  if (!crossing_of(lines, crossing)) return false;
  Eigen::Matrix<double, 6, 2> s02;
  for (int n = 0; n < 2; ++n) {
    const cv::Vec2d& normal = lines[std::size_t(n)].normal;
    const double local_distance = lines[std::size_t(n)].distance - normal.dot(cv::Vec2d(offset.x, offset.y));
    const Eigen::Vector3d lh(-local_distance, window.l0 * normal[0], window.l0 * normal[1]);
    s02.col(n) = compact_from_symmetric(lh * lh.transpose());
  }
  const Eigen::Matrix<double, 6, 2> s20 = tensor * s02 * (s02.transpose() * s02).inverse();
  for (int n = 0; n < 2; ++n) {
    const Eigen::Matrix3d s = symmetric_from_compact(s20.col(n));
    const double k = s(0, 0) / (window.x0 * window.x0);
    if (!(k > 0.0)) return false;
    const Eigen::Vector2d m = s.block<2, 1>(1, 0) / (k * window.x0);
    const Eigen::Matrix2d covariance = s.block<2, 2>(1, 1) / k - m * m.transpose();
    SceneTensorLine& line = lines[std::size_t(n)];
    line.centre = offset + cv::Point2d(m(0), m(1));
    line.covariance = cv::Matx22d(covariance(0, 0), covariance(0, 1), covariance(1, 0), covariance(1, 1));
    line.weight = k;
    const cv::Vec2d along(-line.normal[1], line.normal[0]);
    const cv::Point2d towards = line.centre - crossing;
    line.direction = along.dot(cv::Vec2d(towards.x, towards.y)) >= 0.0 ? along : -along;
  }
  return true;
}

}  // namespace

double SceneTensorLine::direction_angle() const { return std::atan2(direction[1], direction[0]); }

double SceneTensorFeature::opening_angle() const {
  const double dot = lines[0].direction.dot(lines[1].direction);
  return std::acos(std::clamp(dot, -1.0, 1.0));
}

// Nordberg's decomposition of a rank-two S22 = sum_i S20_i (x) S02_i, S02_i = lH_i lH_i^T.
// The readings chosen here (the seed points to [50, 69] for them):
//  1. the S02 space of S22 is the span of its two leading right singular vectors B1, B2;
//  2. both lH_i are orthogonal to the common null vector n of that span, n = (l0, x)
//     up to scale with x the crossing (xH . lH = 0 for x0 = l0, eq. 2.3, rescaled);
//  3. the rank-one members of the span (det = 0 on the plane orthogonal to n) are lH_i lH_i^T;
//  4. S20_i follows by least squares from S22 = [S20_1 S20_2][S02_1 S02_2]^T, and k, m, C
//     from eq. 2.7.
bool extract_lines(const CompactSceneTensor& tensor, const SceneTensorWindow& window, cv::Point2d offset,
                   std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing) {
  // The leading right singular vectors: eigenvectors of M^T M (ascending eigenvalues),
  // several times cheaper than a full SVD and as accurate for the two largest.
  const Eigen::SelfAdjointEigenSolver<CompactSceneTensor> gram(tensor.transpose() * tensor);
  if (gram.info() != Eigen::Success || !(gram.eigenvalues()(4) > 0.0)) return false;
  const Eigen::Matrix3d b1 = symmetric_from_compact(gram.eigenvectors().col(5));
  const Eigen::Matrix3d b2 = symmetric_from_compact(gram.eigenvectors().col(4));

  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> null_solver(b1 * b1 + b2 * b2);
  const Eigen::Matrix3d basis = null_solver.eigenvectors();  // column 0: n; columns 1, 2: its complement
  Eigen::Matrix<double, 3, 2> q = basis.rightCols<2>();
  const Eigen::Matrix2d p1 = q.transpose() * b1 * q, p2 = q.transpose() * b2 * q;

  // det(alpha p1 + beta p2) as a quadratic form in (alpha, beta).
  const double a = p1.determinant(), c = p2.determinant();
  const double b = p1(0, 0) * p2(1, 1) + p2(0, 0) * p1(1, 1) - 2.0 * p1(0, 1) * p2(0, 1);
  Eigen::Matrix2d form;
  form << a, 0.5 * b, 0.5 * b, c;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> form_solver(form);
  const double negative = form_solver.eigenvalues()(0), positive = form_solver.eigenvalues()(1);
  if (!(negative < 0.0 && positive > 0.0)) return false;  // no two distinct rank-one members: parallel lines
  const Eigen::Vector2d e_negative = form_solver.eigenvectors().col(0), e_positive = form_solver.eigenvectors().col(1);

  Eigen::Vector3d line_vectors[2];
  for (int n = 0; n < 2; ++n) {
    const Eigen::Vector2d ab =
        std::sqrt(positive) * e_negative + (n == 0 ? 1.0 : -1.0) * std::sqrt(-negative) * e_positive;
    const Eigen::Matrix2d member = ab(0) * p1 + ab(1) * p2;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> member_solver(member);
    const auto& values = member_solver.eigenvalues();
    const int strongest = std::abs(values(0)) > std::abs(values(1)) ? 0 : 1;
    line_vectors[n] = q * member_solver.eigenvectors().col(strongest);
  }

  // lH = s (-d, l0 n^): normal and signed distance in window coordinates.
  cv::Vec2d normals[2];
  double distances[2];
  for (int n = 0; n < 2; ++n) {
    const Eigen::Vector3d& l = line_vectors[n];
    const double length = std::hypot(l(1), l(2));
    if (!(length > 0.0)) return false;
    normals[n] = cv::Vec2d(l(1) / length, l(2) / length);
    distances[n] = -window.l0 * l(0) / length;
  }
  for (int n = 0; n < 2; ++n) {
    lines[std::size_t(n)].normal = normals[n];
    lines[std::size_t(n)].distance = distances[n] + normals[n].dot(cv::Vec2d(offset.x, offset.y));
  }
  return segments_from_tensor(tensor, window, offset, lines, crossing);
}

namespace {

// Four doubles (GCC vector extension).
using Doubles = double __attribute__((vector_size(32)));

// refine_lines' band in the box [x_min, x_max] x [y_min, y_max]: the pixels farther
// than `exclusion` and closer than `reach` along the line from the crossing, within
// `band` across it, whose tensor energy along the normal dominates, add (energy,
// energy x, energy y, a, b, c) to `sums`. Per row only the columns that can be within
// the band (with a pixel of margin; the exact tests decide) are tested, four at a
// time, branch-free.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void accumulate_band(
    const std::array<cv::Mat, 3>& planes, int x_min, int x_max, int y_min, int y_max, cv::Vec2d normal,
    double distance, cv::Vec2d along, cv::Point2d crossing, double exclusion, double reach, double band,
    double dominance, double sums[6]) {
  const int cols = planes[0].cols;
  Doubles total_w{}, total_x{}, total_y{}, total_a{}, total_b{}, total_c{};
  const double n0 = normal[0], n1 = normal[1];
  for (int y = y_min; y <= y_max; ++y) {
    double low = x_min, high = x_max;
    const double rest = distance - n1 * y;
    if (std::abs(n0) > 1e-12) {
      double a = (rest - band) / n0, b = (rest + band) / n0;
      if (a > b) std::swap(a, b);
      low = std::max(low, std::floor(a) - 1.0);
      high = std::min(high, std::ceil(b) + 1.0);
    } else if (std::abs(rest) > band + 1.0) {
      continue;
    }
    if (low > high) continue;
    const float* a_row = planes[0].ptr<float>(y);
    const float* b_row = planes[1].ptr<float>(y);
    const float* c_row = planes[2].ptr<float>(y);
    const double along_y = along[1] * (y - crossing.y), normal_y = n1 * y - distance;
    for (int x = int(low); x <= int(high); x += 4) {
      Doubles xs, a, b, c;
      for (int lane = 0; lane < 4; ++lane) {
        const int at = std::min(x + lane, cols - 1);  // lanes past `high` are masked below
        xs[lane] = double(x + lane);
        a[lane] = a_row[at];
        b[lane] = b_row[at];
        c[lane] = c_row[at];
      }
      const Doubles s = along[0] * (xs - crossing.x) + along_y;
      const Doubles across = n0 * xs + normal_y;
      const Doubles abs_s = s < 0.0 ? -s : s;
      const Doubles abs_across = across < 0.0 ? -across : across;
      const Doubles trace = a + c;
      const Doubles energy = n0 * n0 * a + 2 * n0 * n1 * b + n1 * n1 * c;
      const auto valid = (abs_s >= exclusion) & (abs_s <= reach) & (abs_across <= band) & (trace > 0.0) &
                         (energy >= dominance * trace) & (xs <= high);
      const Doubles zero{};
      const Doubles w = valid ? energy : zero;
      total_w += w;
      total_x += w * xs;
      total_y += w * double(y);
      total_a += valid ? a : zero;
      total_b += valid ? b : zero;
      total_c += valid ? c : zero;
    }
  }
  const Doubles* totals[6] = {&total_w, &total_x, &total_y, &total_a, &total_b, &total_c};
  for (int k = 0; k < 6; ++k) sums[k] += ((*totals[k])[0] + (*totals[k])[1]) + ((*totals[k])[2] + (*totals[k])[3]);
}

// refine_lines on the tensor's three planes (a, b, c).
bool refine_lines_on_planes(const std::array<cv::Mat, 3>& planes, const CompactSceneTensor& tensor,
                            const SceneTensorWindow& window, cv::Point2d offset, int iterations,
                            std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing) {
  if (!crossing_of(lines, crossing)) return false;
  const int rows = planes[0].rows, cols = planes[0].cols;
  const double reach = window.radius() + 4.0;  // pixels from the crossing
  const double band = 3.5;                     // pixels across the line
  for (int iteration = 0; iteration < iterations; ++iteration) {
    const double cosine = std::min(1.0, std::abs(lines[0].normal.dot(lines[1].normal)));
    const double angle = std::acos(cosine);  // between the lines, [0, pi/2]
    // The blurred edges of the two lines overlap within about 2.5 px of each other.
    const double exclusion = std::max(3.0, band / std::max(std::sin(angle), 0.1));
    // A pixel belongs to a line when its energy along that normal dominates: the
    // other line's normal carries cos^2(angle) of its energy.
    const double dominance = 0.5 * (1.0 + cosine * cosine);
    std::array<SceneTensorLine, 2> refined = lines;
    for (int n = 0; n < 2; ++n) {
      const SceneTensorLine& line = lines[std::size_t(n)];
      const cv::Vec2d along(-line.normal[1], line.normal[0]);
      double sums[6] = {};  // energy, energy x, energy y, a, b, c of the line's pixels
      const int x_min = std::max(0, int(std::floor(crossing.x - reach))),
                x_max = std::min(cols - 1, int(std::ceil(crossing.x + reach)));
      const int y_min = std::max(0, int(std::floor(crossing.y - reach))),
                y_max = std::min(rows - 1, int(std::ceil(crossing.y + reach)));
      accumulate_band(planes, x_min, x_max, y_min, y_max, line.normal, line.distance, along, crossing, exclusion,
                      reach, band, dominance, sums);
      const double sum_w = sums[0], sx = sums[1], sy = sums[2], ta = sums[3], tb = sums[4], tc = sums[5];
      if (!(sum_w > 0.0)) return false;
      const double mx = sx / sum_w, my = sy / sum_w;
      // The normal from the summed tensors (a positional fit of the pixels would be
      // biased by the grid sampling of a short, wide band); the offset from the
      // energy centroid (the edge energy is symmetric across a step edge).
      Eigen::Matrix2d summed;
      summed << ta, tb, tb, tc;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(summed);
      cv::Vec2d normal(solver.eigenvectors()(0, 1), solver.eigenvectors()(1, 1));  // dominant gradient
      if (normal.dot(line.normal) < 0) normal = -normal;
      refined[std::size_t(n)].normal = normal;
      refined[std::size_t(n)].distance = normal.dot(cv::Vec2d(mx, my));
    }
    cv::Point2d moved;
    if (!crossing_of(refined, moved)) return false;
    lines = refined;
    crossing = moved;
  }
  return segments_from_tensor(tensor, window, offset, lines, crossing);
}

// S22 analysed at one pixel.
struct AnalysedPixel {
  float response = 0.0f, norm = 0.0f;
  cv::Vec3f rank;
};

AnalysedPixel analysed_from(const double s[3], float norm) {
  const RankMeasure c = rank_measure(s[0], s[1], s[2]);
  return {float(c.c2 * norm), norm, cv::Vec3f(float(c.c1), float(c.c2), float(c.c3))};
}

// |S22| of the block's pixel (the same float sum as norm_and_bound).
float block_norm(const float block[36][kChunk], int offset) {
  float p1 = 0.0f;
  for (int e = 0; e < 36; ++e) p1 += block[e][offset] * block[e][offset];
  return std::sqrt(p1);
}

// Grid pixels whose response is at least this share of every grid neighbour's start
// climbs. Measured against grid_step 1 on OpenCV's aero1, building, graf1 and left01
// (threshold 0.05): 0.9 finds 85-93 % of the features, 0.8 95-97 %, 0.75 97.1-98.3 %,
// 0.7 97.8-98.8 % (6 % slower than 0.75), 0.5 and below 98-99 % (the rest are peaks
// that no grid pixel climbs to).
constexpr float kClimbRatio = 0.75f;

// Whether no neighbour in the 3x3 neighbourhood of (x, y) exceeds ratio times its response.
bool near_peak(const cv::Mat& response, int x, int y, float ratio) {
  const float r = response.at<float>(y, x);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if ((!dx && !dy) || xx < 0 || yy < 0 || xx >= response.cols || yy >= response.rows) continue;
      if (ratio * response.at<float>(yy, xx) > r) return false;
    }
  return true;
}

// Whether (x, y) of `response` is a peak: no neighbour in its 3x3 neighbourhood is
// larger, ties going to the first pixel in raster order.
bool is_peak(const cv::Mat& response, int x, int y) {
  const float r = response.at<float>(y, x);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if (!dx && !dy) continue;
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= response.cols || yy >= response.rows) continue;
      const float other = response.at<float>(yy, xx);
      if (other > r || (other == r && (dy < 0 || (dy == 0 && dx < 0)))) return false;
    }
  return true;
}

// A grid pixel whose response may pass the final threshold, with its 37 moments
// (grid step 1 only).
struct Candidate {
  cv::Point pixel;
  std::array<float, SceneTensorMoments::kCount> moments;
};

// A peak of the full-resolution response (or a pixel analysed on the way to one).
struct Peak {
  cv::Point pixel;
  float response, norm;
  cv::Vec3f rank;
  std::array<float, SceneTensorMoments::kCount> moments;
  cv::Point destination{-1, -1};  // where a climb through this pixel ends, once known
};

// From `start`, moves to the largest response of the 3x3 full-resolution
// neighbourhood (ties to the first in raster order) until the pixel itself is the
// largest: a peak of the full-resolution response, as is_peak defines it.
// The full-resolution pixels the climbs analysed, found by pixel through an index
// image kept between calls (entries reset after use, not per call).
class EvaluatedPixels {
 public:
  // Forgets the previous call's pixels (also after an exception).
  void start(cv::Size size) {
    if (size != size_) {
      size_ = size;
      index_.assign(std::size_t(size.area()), -1);
    } else {
      for (const Peak& p : pixels_) index_[std::size_t(p.pixel.y * size_.width + p.pixel.x)] = -1;
    }
    pixels_.clear();
  }
  const Peak* find(cv::Point p) const {
    const int at = index_[std::size_t(p.y * size_.width + p.x)];
    return at < 0 ? nullptr : &pixels_[std::size_t(at)];
  }
  void add(const Peak& peak) {
    index_[std::size_t(peak.pixel.y * size_.width + peak.pixel.x)] = int(pixels_.size());
    pixels_.push_back(peak);
  }
  const std::vector<Peak>& pixels() const { return pixels_; }
  Peak& at(cv::Point p) { return pixels_[std::size_t(index_[std::size_t(p.y * size_.width + p.x)])]; }
  std::vector<cv::Point>& path() { return path_; }  // a reused buffer for climb()

 private:
  cv::Size size_;
  std::vector<int> index_;
  std::vector<Peak> pixels_;
  std::vector<cv::Point> path_;
};

Peak climb(SceneTensorMoments& tile, const std::array<cv::Mat, 3>& planes,
           const std::vector<SceneTensorMoments::AssemblyTerm>& terms, cv::Point start, EvaluatedPixels& evaluated,
           PixelBatch& batch) {
  const int rows = planes[0].rows, cols = planes[0].cols;
  const cv::Rect image(0, 0, cols, rows);
  alignas(64) float block[36][kChunk];
  const float* moment_rows[SceneTensorMoments::kCount];
  cv::Point at = start;
  // The climb is deterministic: once it reaches a pixel an earlier climb passed, it
  // ends where that one did. The pixels passed learn where they lead.
  std::vector<cv::Point>& path = evaluated.path();
  path.clear();
  // Each move raises the response: the climb ends; the bound only guards against a bug.
  for (int move = 0; move < rows * cols; ++move) {
    if (const Peak* known = evaluated.find(at); known && known->destination.x >= 0) {
      at = known->destination;
      break;
    }
    path.push_back(at);
    const cv::Rect neighbourhood = cv::Rect(at.x - 1, at.y - 1, 3, 3) & image;
    bool missing = false;
    for (int y = neighbourhood.y; y < neighbourhood.y + neighbourhood.height && !missing; ++y)
      for (int x = neighbourhood.x; x < neighbourhood.x + neighbourhood.width && !missing; ++x)
        missing = !evaluated.find({x, y});
    if (missing) {
      tile.compute(planes, neighbourhood, 1);
      Peak pending[kPixelLanes];
      auto flush = [&] {
        double values[kPixelLanes][3];
        const int count = batch.count;
        batch.run(values);
        for (int k = 0; k < count; ++k) {
          const AnalysedPixel analysed = analysed_from(values[k], pending[k].norm);
          pending[k].response = analysed.response;
          pending[k].rank = analysed.rank;
          evaluated.add(pending[k]);
        }
      };
      for (int j = 0; j < neighbourhood.height; ++j) {
        for (int n = 0; n < SceneTensorMoments::kCount; ++n) moment_rows[n] = tile.image(n).ptr<float>(j);
        assemble_block(terms, moment_rows, 0, block);
        for (int i = 0; i < neighbourhood.width; ++i) {
          const cv::Point pixel(neighbourhood.x + i, neighbourhood.y + j);
          if (evaluated.find(pixel)) continue;
          Peak& peak = pending[batch.count];
          peak.pixel = pixel;
          peak.norm = block_norm(block, i);
          for (int n = 0; n < SceneTensorMoments::kCount; ++n) peak.moments[std::size_t(n)] = moment_rows[n][i];
          batch.add(block, i);
          if (batch.count == kPixelLanes) flush();
        }
      }
      if (batch.count > 0) flush();
    }
    cv::Point best = at;
    float best_response = evaluated.find(at)->response;
    for (int y = neighbourhood.y; y < neighbourhood.y + neighbourhood.height; ++y)
      for (int x = neighbourhood.x; x < neighbourhood.x + neighbourhood.width; ++x) {
        const float r = evaluated.find({x, y})->response;
        // Raster order: an earlier pixel wins a tie.
        const bool earlier = y < best.y || (y == best.y && x < best.x);
        if (r > best_response || (r == best_response && earlier)) best = {x, y}, best_response = r;
      }
    if (best == at) break;
    at = best;
  }
  for (const cv::Point p : path) evaluated.at(p).destination = at;
  return *evaluated.find(at);
}

}  // namespace

// Each line is refitted to the pixels near it whose
// tensor is dominated by its own normal, farther than a few pixels from the crossing.
bool refine_lines(const cv::Mat& orientation_tensor, const CompactSceneTensor& tensor, const SceneTensorWindow& window,
                  cv::Point2d offset, int iterations, std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing) {
  if (orientation_tensor.empty() || orientation_tensor.type() != CV_32FC3)
    throw std::invalid_argument("refine_lines: the orientation tensor must be a non-empty CV_32FC3 image");
  std::array<cv::Mat, 3> planes;
  cv::split(orientation_tensor, planes.data());
  return refine_lines_on_planes(planes, tensor, window, offset, iterations, lines, crossing);
}

struct SceneTensorDetector::Workspace {
  OrientationTensorPlanes tensor;
  // On the analysis grid.
  cv::Mat norm, bound, rank, response;
  cv::Mat analysed;  // CV_8U
  // Moment buffers for the strips (one per strip running at once) and for the tiles of the peak climbs.
  std::mutex pool_mutex;
  std::vector<std::unique_ptr<SceneTensorMoments>> pool;
  SceneTensorMoments tile;
  EvaluatedPixels evaluated;
};

SceneTensorDetector::SceneTensorDetector(const SceneTensorParams& params)
    : params_(params), workspace_(std::make_unique<Workspace>()) {
  if (!(params.threshold >= 0.0 && params.threshold < 1.0))
    throw std::invalid_argument("detect_scene_tensor_features: threshold must be in [0, 1)");
  if (params.grid_step < 1 || params.grid_step > 4)
    throw std::invalid_argument("detect_scene_tensor_features: grid_step must be 1 to 4");
  workspace_->tile = SceneTensorMoments(params.window);
}
SceneTensorDetector::~SceneTensorDetector() = default;
SceneTensorDetector::SceneTensorDetector(SceneTensorDetector&&) noexcept = default;
SceneTensorDetector& SceneTensorDetector::operator=(SceneTensorDetector&&) noexcept = default;

SceneTensorFeatures SceneTensorDetector::detect(const cv::Mat& image, SceneTensorMaps* maps) {
  orientation_tensor_planes(image, params_.orientation, workspace_->tensor);
  return detect_on_planes(workspace_->tensor.abc, maps);
}

SceneTensorFeatures SceneTensorDetector::detect_from_tensor(const cv::Mat& orientation_tensor, SceneTensorMaps* maps) {
  if (orientation_tensor.empty() || orientation_tensor.type() != CV_32FC3)
    throw std::invalid_argument(
        "detect_scene_tensor_features: the orientation tensor must be a non-empty CV_32FC3 image");
  cv::split(orientation_tensor, workspace_->tensor.abc.data());
  return detect_on_planes(workspace_->tensor.abc, maps);
}

SceneTensorFeatures SceneTensorDetector::detect_on_planes(const std::array<cv::Mat, 3>& planes,
                                                          SceneTensorMaps* maps) {
  const SceneTensorParams& params = params_;
  Workspace& work = *workspace_;
  const SceneTensorMoments assembly(params.window);  // the table 2.2 terms
  const std::vector<SceneTensorMoments::AssemblyTerm>& terms = assembly.terms();
  const std::vector<SceneTensorMoments::NormBoundTerm>& norm_bound_terms = assembly.norm_bound_terms();
  const int rows = planes[0].rows, cols = planes[0].cols;
  const int step = params.grid_step;
  // The analysis grid: image pixel step (i, j).
  const int grid_rows = (rows + step - 1) / step, grid_cols = (cols + step - 1) / step;

  // The image is processed in strips of grid rows, each from its 37 moment images to
  // its analysed pixels while the moments are in cache (the 37 full-size images would
  // be 45 MB at 640x480, written and read twice).
  const int strip_rows = step == 1 ? 32 : 16;
  const int strips = (grid_rows + strip_rows - 1) / strip_rows;
  work.norm.create(grid_rows, grid_cols, CV_32F);
  work.bound.create(grid_rows, grid_cols, CV_32F);
  work.rank.create(grid_rows, grid_cols, CV_32FC3);
  work.response.create(grid_rows, grid_cols, CV_32F);
  work.response.setTo(cv::Scalar::all(0));
  work.analysed.create(grid_rows, grid_cols, CV_8U);
  work.analysed.setTo(cv::Scalar::all(0));
  cv::Mat& norm = work.norm;
  cv::Mat& bound = work.bound;
  cv::Mat& rank = work.rank;
  cv::Mat& response = work.response;
  // Running maxima over the strips done so far. Pixels whose bound is below
  // threshold * (the largest response found so far) cannot pass threshold * (the
  // image's largest response), which is at least as large: analysing the others gives
  // the result of analysing every pixel. Per strip a first cut at threshold * (the
  // largest bound so far) finds strong responses quickly, a second cut analyses the rest.
  std::atomic<double> max_bound{0.0}, max_response{0.0};
  // On a coarser grid a full-resolution peak just above the threshold may have every
  // grid neighbour just below it, and is missed. Analysing the grid down to a lower
  // threshold finds those too, but measured 40 % slower on the benchmark image for
  // peaks within a few per cent of the threshold, which are fragile anyway.
  const double grid_threshold = params.threshold;
  // Grid pixels whose response may pass the final threshold, with their 37 moments.
  std::vector<std::vector<Candidate>> strip_candidates(static_cast<std::size_t>(strips));
  cv::parallel_for_(cv::Range(0, strips), [&](const cv::Range& range) {
    std::unique_ptr<SceneTensorMoments> moments;
    {
      const std::lock_guard<std::mutex> lock(work.pool_mutex);
      if (!work.pool.empty()) {
        moments = std::move(work.pool.back());
        work.pool.pop_back();
      }
    }
    if (!moments) moments = std::make_unique<SceneTensorMoments>(params.window);
    alignas(64) float block[36][kChunk];
    const float* moment_rows[SceneTensorMoments::kCount];
    PixelBatch batch;  // its lanes' bases carry over from pixel to pixel
    for (int strip = range.start; strip < range.end; ++strip) {
      const int y_begin = strip * strip_rows, y_end = std::min(grid_rows, y_begin + strip_rows);
      moments->compute(planes, cv::Rect(0, step * y_begin, cols, step * (y_end - 1 - y_begin) + 1), step);
      auto rows_of = [&](int y) {
        for (int n = 0; n < SceneTensorMoments::kCount; ++n)
          moment_rows[n] = moments->image(n).ptr<float>(y - y_begin);
      };
      // Pass 1: |S22| and an upper bound of the response (see norm_and_bound).
      float strip_max_bound = 0.0f;
      for (int y = y_begin; y < y_end; ++y) {
        rows_of(y);
        float* u = bound.ptr<float>(y);
        // Blocks that cannot reach the cut already known are not assembled.
        const float skip_below = float(grid_threshold * max_response.load());
        norm_and_bound(terms, norm_bound_terms, moment_rows, grid_cols, skip_below, norm.ptr<float>(y), u);
        for (int x = 0; x < grid_cols; ++x) strip_max_bound = std::max(strip_max_bound, u[x]);
      }
      atomic_max(max_bound, double(strip_max_bound));
      auto analyse = [&](bool by_bound) {
        for (int y = y_begin; y < y_end; ++y) {
          const double minimum_bound = grid_threshold * (by_bound ? max_bound.load() : max_response.load());
          const float* n = norm.ptr<float>(y);
          const float* u = bound.ptr<float>(y);
          uchar* done = work.analysed.ptr<uchar>(y);
          bool any = false;
          for (int x = 0; x < grid_cols && !any; ++x) any = !done[x] && u[x] >= minimum_bound && u[x] > 0.0f;
          if (!any) continue;
          rows_of(y);
          int assembled = -1;  // first pixel of the block in `block`
          double row_max = 0.0;
          int pending[kPixelLanes];
          auto flush = [&] {
            double values[kPixelLanes][3];
            const int count = batch.count;
            batch.run(values);
            for (int k = 0; k < count; ++k) {
              const int x = pending[k];
              const AnalysedPixel pixel = analysed_from(values[k], n[x]);
              rank.at<cv::Vec3f>(y, x) = pixel.rank;
              response.at<float>(y, x) = pixel.response;
              row_max = std::max(row_max, double(pixel.response));
              if (pixel.response >= grid_threshold * std::max(row_max, max_response.load()) &&
                  pixel.response > 0.0f) {
                Candidate candidate{{x, y}, {}};
                if (step == 1)  // on a coarser grid the climbs compute their own moments
                  for (int i = 0; i < SceneTensorMoments::kCount; ++i)
                    candidate.moments[std::size_t(i)] = moment_rows[i][x];
                strip_candidates[std::size_t(strip)].push_back(candidate);
              }
            }
          };
          for (int x = 0; x < grid_cols; ++x) {
            if (done[x] || u[x] < minimum_bound || !(u[x] > 0.0f)) continue;
            done[x] = 1;
            const int x0 = x - x % kChunk;
            if (assembled != x0) {
              assemble_block(terms, moment_rows, x0, block);
              assembled = x0;
            }
            pending[batch.count] = x;
            batch.add(block, x - x0);
            if (batch.count == kPixelLanes) flush();
          }
          if (batch.count > 0) flush();
          atomic_max(max_response, row_max);
        }
      };
      analyse(true);
      analyse(false);
    }
    const std::lock_guard<std::mutex> lock(work.pool_mutex);
    work.pool.push_back(std::move(moments));
  });
  if (!std::isfinite(max_bound.load()) || !cv::checkRange(norm))
    throw std::invalid_argument("detect_scene_tensor_features: non-finite values (NaN or inf) in the image");

  // The peaks: on a grid of step 1 the grid's peaks themselves; on a coarser grid each
  // grid peak climbs at full resolution to a peak of the full-resolution response.
  std::vector<Peak> peaks;
  const double grid_cut = std::max(grid_threshold * max_response.load(), 1e-300);
  EvaluatedPixels& evaluated = work.evaluated;  // full-resolution pixels analysed by the climbs
  evaluated.start(cv::Size(cols, rows));
  PixelBatch climb_batch;  // warm starts carry over from climb to climb (mostly neighbours)
  std::vector<cv::Point> starts;  // grid pixels that climb
  for (const std::vector<Candidate>& strip : strip_candidates)
    for (const Candidate& candidate : strip) {
      const int x = candidate.pixel.x, y = candidate.pixel.y;
      const float r = response.at<float>(y, x);
      if (r < grid_cut) continue;
      if (step == 1) {
        if (!is_peak(response, x, y)) continue;
        peaks.push_back({candidate.pixel, r, norm.at<float>(y, x), rank.at<cv::Vec3f>(y, x), candidate.moments});
        continue;
      }
      // A peak of the full-resolution response may lie between grid pixels that are
      // all exceeded by a grid neighbour (on a ridge of c2 |S22| with several maxima):
      // every grid pixel close to the largest of its neighbourhood starts a climb.
      if (near_peak(response, x, y, kClimbRatio)) starts.push_back(candidate.pixel);
    }
  // Weakest first: a climb from a stronger start often lies on a weaker one's path and
  // then costs nothing.
  std::stable_sort(starts.begin(), starts.end(),
                   [&](cv::Point a, cv::Point b) { return response.at<float>(a) < response.at<float>(b); });
  for (const cv::Point g : starts)
    peaks.push_back(climb(work.tile, planes, terms, step * g, evaluated, climb_batch));
  if (step > 1) {
    // Climbs that met end on the same pixel: keep one.
    std::sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) {
      return std::tie(a.pixel.y, a.pixel.x) < std::tie(b.pixel.y, b.pixel.x);
    });
    peaks.erase(std::unique(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.pixel == b.pixel; }),
                peaks.end());
  }
  double max_peak = max_response.load();
  for (const Peak& peak : peaks) max_peak = std::max(max_peak, double(peak.response));
  const double minimum_response = std::max(params.threshold * max_peak, 1e-300);

  // Which pixels beyond those that matter were analysed depends on the order the
  // strips ran in (threads): the maps keep only the pixels whose bound reaches the
  // grid's cut, the same set whatever the order, and the pixels the climbs analysed.
  if (maps) {
    cv::Mat grid_rank = rank.clone(), grid_response = response.clone();
    const float cut = float(grid_threshold * max_response.load());
    for (int y = 0; y < grid_rows; ++y) {
      const float* u = bound.ptr<float>(y);
      const uchar* done = work.analysed.ptr<uchar>(y);
      float* r = grid_response.ptr<float>(y);
      cv::Vec3f* c = grid_rank.ptr<cv::Vec3f>(y);
      for (int x = 0; x < grid_cols; ++x)
        if (!(done[x] && u[x] >= cut && u[x] > 0.0f)) r[x] = 0.0f, c[x] = cv::Vec3f(0.0f, 0.0f, 0.0f);
    }
    if (step == 1) {
      *maps = {grid_rank, grid_response, norm.clone()};
    } else {
      // Each grid value over its step x step block, then the climbs' pixels.
      const cv::Rect image_rect(0, 0, cols, rows);
      auto full = [&](const cv::Mat& grid) {
        cv::Mat out;
        cv::resize(grid, out, cv::Size(grid_cols * step, grid_rows * step), 0, 0, cv::INTER_NEAREST);
        return out(image_rect).clone();
      };
      *maps = {full(grid_rank), full(grid_response), full(norm)};
      for (const Peak& pixel : evaluated.pixels()) {
        maps->rank.at<cv::Vec3f>(pixel.pixel) = pixel.rank;
        maps->response.at<float>(pixel.pixel) = pixel.response;
        maps->norm.at<float>(pixel.pixel) = pixel.norm;
      }
    }
  }

  // Strongest first (ties in raster order), each kept unless a stronger feature's
  // crossing lies within min_separation: the same as building every feature and
  // then merging, but max_features ends the work early.
  std::stable_sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.response > b.response; });
  SceneTensorFeatures features;
  auto separated = [&](cv::Point2d position, double separation) {
    for (const SceneTensorFeature& kept : features) {
      const cv::Point2d d = kept.position - position;
      if (d.x * d.x + d.y * d.y < separation * separation) return false;
    }
    return true;
  };
  for (const Peak& peak : peaks) {
    if (peak.response < minimum_response) break;
    if (params.max_features > 0 && int(features.size()) >= params.max_features) break;
    const int x = peak.pixel.x, y = peak.pixel.y;
    SceneTensorFeature feature;
    feature.peak = peak.pixel;
    feature.response = peak.response;
    feature.norm = peak.norm;
    feature.rank = {peak.rank[0], peak.rank[1], peak.rank[2]};
    const CompactSceneTensor s22 = assembly.compact_from(peak.moments.data());
    if (!extract_lines(s22, params.window, cv::Point2d(x, y), feature.lines, feature.position)) continue;
    if (params.refine_iterations > 0 &&
        !refine_lines_on_planes(planes, s22, params.window, cv::Point2d(x, y), params.refine_iterations,
                                feature.lines, feature.position))
      continue;
    const cv::Point2d shift = feature.position - cv::Point2d(x, y);
    if (std::hypot(shift.x, shift.y) > params.max_crossing_distance) continue;
    const double cosine = std::abs(feature.lines[0].normal.dot(feature.lines[1].normal));
    if (std::acos(std::min(1.0, cosine)) < params.min_line_angle) continue;
    if (separated(feature.position, params.min_separation)) features.push_back(feature);
  }
  return features;
}

SceneTensorFeatures detect_scene_tensor_features(const cv::Mat& image, const SceneTensorParams& params,
                                                 SceneTensorMaps* maps) {
  SceneTensorDetector detector(params);
  return detector.detect(image, maps);
}

SceneTensorFeatures detect_scene_tensor_features_from_tensor(const cv::Mat& tensor, const SceneTensorParams& params,
                                                             SceneTensorMaps* maps) {
  SceneTensorDetector detector(params);
  return detector.detect_from_tensor(tensor, maps);
}

}  // namespace visatec::features
