// The three largest singular values of compact S22 matrices, kPixelLanes at a time
// (the rank measure of seed eq. 2.16 needs them at every analysed pixel).
#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "cpu_dispatch.hpp"
#include "scene_tensor_detail.hpp"

namespace visatec::features::detail {
namespace {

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
VISATEC_TARGET_CLONES void singular_values_impl(const PixelDoubles m[36], PixelDoubles basis[18], int count,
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

}  // namespace

// Built for x86-64-v4, v3 and the baseline (target_clones cannot be declared in a
// header shared with the callers).
void top_singular_values_lanes(const PixelDoubles m[36], PixelDoubles basis[18], int count,
                               double out[kPixelLanes][3]) {
  singular_values_impl(m, basis, count, out);
}

}  // namespace visatec::features::detail
