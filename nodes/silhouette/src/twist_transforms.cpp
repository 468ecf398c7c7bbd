#include "visatec/silhouette/twist_transforms.hpp"

#include <cmath>
#include <complex>
#include <mutex>
#include <vector>

#include <Eigen/Geometry>
#include <fftw3.h>

namespace visatec::silhouette {
namespace {

using Eigen::ArrayXXcd;
using Eigen::ArrayXXd;
using Eigen::Vector3d;

// FFTW's planner is not thread-safe; execution of a plan is.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

// Eigen arrays are column-major: an R x C array is FFTW's row-major C x R,
// and the 2D transform is the same either way round.
ArrayXXcd complex_fft(const ArrayXXcd& in, int sign) {
  ArrayXXcd out(in.rows(), in.cols());
  ArrayXXcd copy = in;  // FFTW's interface takes non-const input
  fftw_plan plan;
  {
    std::lock_guard lock(planner_mutex());
    plan = fftw_plan_dft_2d(int(in.cols()), int(in.rows()), reinterpret_cast<fftw_complex*>(copy.data()),
                            reinterpret_cast<fftw_complex*>(out.data()), sign, FFTW_ESTIMATE);
  }
  fftw_execute(plan);
  {
    std::lock_guard lock(planner_mutex());
    fftw_destroy_plan(plan);
  }
  return out;
}

ArrayXXd separable_hartley(const ArrayXXd& in) {
  ArrayXXd out(in.rows(), in.cols());
  ArrayXXd copy = in;
  fftw_plan plan;
  {
    std::lock_guard lock(planner_mutex());
    plan = fftw_plan_r2r_2d(int(in.cols()), int(in.rows()), copy.data(), out.data(), FFTW_DHT, FFTW_DHT,
                            FFTW_ESTIMATE);
  }
  fftw_execute(plan);
  {
    std::lock_guard lock(planner_mutex());
    fftw_destroy_plan(plan);
  }
  return out;
}

int negated(int k, int n) { return (n - k) % n; }

template <class Array>
Array masked(const Array& spectrum, int phase_vectors) {
  Array out = spectrum;
  for (int j = 0; j < out.cols(); ++j)
    for (int i = 0; i < out.rows(); ++i)
      if (!kept_frequency(i, int(out.rows()), phase_vectors) || !kept_frequency(j, int(out.cols()), phase_vectors))
        out(i, j) = 0.0;
  return out;
}

struct Basis {
  Vector3d l, m, n;
};
Basis symplectic_basis(const Vector3d& axis) {
  Basis b;
  b.l = axis.normalized();
  Eigen::Index least;
  b.l.cwiseAbs().minCoeff(&least);
  b.m = b.l.cross(Vector3d::Unit(least)).normalized();
  b.n = b.l.cross(b.m);
  return b;
}

// The kept frequency indices of one axis and e^{2 pi i m / n} for m = 0..n-1.
std::vector<int> kept_indices(int n, int phase_vectors) {
  std::vector<int> out;
  for (int k = 0; k < n; ++k)
    if (kept_frequency(k, n, phase_vectors)) out.push_back(k);
  return out;
}
std::vector<std::complex<double>> unit_roots(int n) {
  std::vector<std::complex<double>> out(n);
  for (int m = 0; m < n; ++m) out[m] = std::polar(1.0, 2.0 * M_PI * m / n);
  return out;
}

}  // namespace

bool kept_frequency(int k, int n, int phase_vectors) {
  const int signed_k = k <= n / 2 ? k : k - n;
  return std::abs(signed_k) <= phase_vectors;
}

ArrayXXcd fourier_transform(const ArrayXXd& samples) { return complex_fft(samples.cast<std::complex<double>>(), FFTW_FORWARD); }

ArrayXXd inverse_fourier_transform(const ArrayXXcd& spectrum, int phase_vectors) {
  return complex_fft(masked(spectrum, phase_vectors), FFTW_BACKWARD).real() / double(spectrum.size());
}

ArrayXXd hartley_transform(const ArrayXXd& samples) {
  const ArrayXXd s = separable_hartley(samples);
  const int r = int(s.rows()), c = int(s.cols());
  ArrayXXd h(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i)
      h(i, j) = 0.5 * (s(i, j) + s(negated(i, r), j) + s(i, negated(j, c)) - s(negated(i, r), negated(j, c)));
  return h;
}

ArrayXXd inverse_hartley_transform(const ArrayXXd& spectrum, int phase_vectors) {
  return hartley_transform(masked(spectrum, phase_vectors)) / double(spectrum.size());
}

ArrayXXcd fourier_from_hartley(const ArrayXXd& h) {
  const int r = int(h.rows()), c = int(h.cols());
  ArrayXXcd f(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) {
      const double mirrored = h(negated(i, r), negated(j, c));
      f(i, j) = {0.5 * (h(i, j) + mirrored), -0.5 * (h(i, j) - mirrored)};
    }
  return f;
}

Vector3d default_quaternion_axis() { return Vector3d::Ones().normalized(); }

QuaternionSpectrum quaternion_fourier_transform(const std::array<ArrayXXd, 3>& q, const Vector3d& axis) {
  const Basis b = symplectic_basis(axis);
  const auto component = [&](const Vector3d& e) { return e.x() * q[0] + e.y() * q[1] + e.z() * q[2]; };
  ArrayXXcd a(q[0].rows(), q[0].cols()), bm(q[0].rows(), q[0].cols());
  a.real().setZero();
  a.imag() = component(b.l);
  bm.real() = component(b.m);
  bm.imag() = component(b.n);
  const ArrayXXcd fa = complex_fft(a, FFTW_FORWARD), fb = complex_fft(bm, FFTW_FORWARD);
  QuaternionSpectrum p;
  p.axis = b.l;
  p.w = fa.real();
  p.x = fa.imag() * b.l.x() + fb.real() * b.m.x() + fb.imag() * b.n.x();
  p.y = fa.imag() * b.l.y() + fb.real() * b.m.y() + fb.imag() * b.n.y();
  p.z = fa.imag() * b.l.z() + fb.real() * b.m.z() + fb.imag() * b.n.z();
  return p;
}

std::array<ArrayXXd, 3> inverse_quaternion_fourier_transform(const QuaternionSpectrum& p, int phase_vectors) {
  const Basis b = symplectic_basis(p.axis);
  const auto along = [&](const Vector3d& e) -> ArrayXXd { return e.x() * p.x + e.y() * p.y + e.z() * p.z; };
  ArrayXXcd a(p.w.rows(), p.w.cols()), bm(p.w.rows(), p.w.cols());
  a.real() = p.w;
  a.imag() = along(b.l);
  bm.real() = along(b.m);
  bm.imag() = along(b.n);
  const double n = double(p.w.size());
  const ArrayXXcd qa = complex_fft(masked(a, phase_vectors), FFTW_BACKWARD) / n;
  const ArrayXXcd qb = complex_fft(masked(bm, phase_vectors), FFTW_BACKWARD) / n;
  std::array<ArrayXXd, 3> out;
  for (int c = 0; c < 3; ++c)
    out[c] = qa.imag() * b.l[c] + qb.real() * b.m[c] + qb.imag() * b.n[c];
  return out;
}

QuaternionSpectrum direct_quaternion_fourier_transform(const std::array<ArrayXXd, 3>& q, const Vector3d& axis) {
  const int r = int(q[0].rows()), c = int(q[0].cols());
  QuaternionSpectrum p{ArrayXXd::Zero(r, c), ArrayXXd::Zero(r, c), ArrayXXd::Zero(r, c), ArrayXXd::Zero(r, c),
                       axis.normalized()};
  const Eigen::Quaterniond l(0.0, p.axis.x(), p.axis.y(), p.axis.z());
  for (int k2 = 0; k2 < c; ++k2)
    for (int k1 = 0; k1 < r; ++k1) {
      Eigen::Quaterniond sum(0, 0, 0, 0);
      for (int n2 = 0; n2 < c; ++n2)
        for (int n1 = 0; n1 < r; ++n1) {
          const double theta = 2.0 * M_PI * (double(k1) * n1 / r + double(k2) * n2 / c);
          // exp(-l theta) = cos(theta) - l sin(theta)
          const Eigen::Quaterniond e(std::cos(theta), -std::sin(theta) * l.x(), -std::sin(theta) * l.y(),
                                     -std::sin(theta) * l.z());
          const Eigen::Quaterniond term = e * Eigen::Quaterniond(0.0, q[0](n1, n2), q[1](n1, n2), q[2](n1, n2));
          sum.coeffs() += term.coeffs();
        }
      p.w(k1, k2) = sum.w();
      p.x(k1, k2) = sum.x();
      p.y(k1, k2) = sum.y();
      p.z(k1, k2) = sum.z();
    }
  return p;
}

ArrayXXd direct_inverse_fourier_transform(const ArrayXXcd& spectrum, int phase_vectors) {
  const int r = int(spectrum.rows()), c = int(spectrum.cols());
  const auto k1s = kept_indices(r, phase_vectors), k2s = kept_indices(c, phase_vectors);
  const auto root1 = unit_roots(r), root2 = unit_roots(c);
  ArrayXXd out(r, c);
  for (int n2 = 0; n2 < c; ++n2)
    for (int n1 = 0; n1 < r; ++n1) {
      double sum = 0.0;
      for (int k2 : k2s)
        for (int k1 : k1s) sum += (spectrum(k1, k2) * root1[(k1 * n1) % r] * root2[(k2 * n2) % c]).real();
      out(n1, n2) = sum / (double(r) * c);
    }
  return out;
}

ArrayXXd direct_inverse_hartley_transform(const ArrayXXd& spectrum, int phase_vectors) {
  const int r = int(spectrum.rows()), c = int(spectrum.cols());
  const auto k1s = kept_indices(r, phase_vectors), k2s = kept_indices(c, phase_vectors);
  const auto root1 = unit_roots(r), root2 = unit_roots(c);
  ArrayXXd out(r, c);
  for (int n2 = 0; n2 < c; ++n2)
    for (int n1 = 0; n1 < r; ++n1) {
      double sum = 0.0;
      for (int k2 : k2s)
        for (int k1 : k1s) {
          const std::complex<double> e = root1[(k1 * n1) % r] * root2[(k2 * n2) % c];
          sum += spectrum(k1, k2) * (e.real() + e.imag());  // cas
        }
      out(n1, n2) = sum / (double(r) * c);
    }
  return out;
}

std::array<ArrayXXd, 3> direct_inverse_quaternion_fourier_transform(const QuaternionSpectrum& p, int phase_vectors) {
  const int r = int(p.w.rows()), c = int(p.w.cols());
  const auto k1s = kept_indices(r, phase_vectors), k2s = kept_indices(c, phase_vectors);
  const Vector3d l = p.axis;
  const auto root1 = unit_roots(r), root2 = unit_roots(c);
  std::array<ArrayXXd, 3> out{ArrayXXd(r, c), ArrayXXd(r, c), ArrayXXd(r, c)};
  for (int n2 = 0; n2 < c; ++n2)
    for (int n1 = 0; n1 < r; ++n1) {
      Vector3d sum = Vector3d::Zero();
      for (int k2 : k2s)
        for (int k1 : k1s) {
          const std::complex<double> e = root1[(k1 * n1) % r] * root2[(k2 * n2) % c];
          const double cs = e.real(), sn = e.imag();
          // vector part of (cos + l sin) (w + v)
          const Vector3d v(p.x(k1, k2), p.y(k1, k2), p.z(k1, k2));
          sum += cs * v + sn * p.w(k1, k2) * l + sn * l.cross(v);
        }
      for (int k = 0; k < 3; ++k) out[k](n1, n2) = sum[k] / (double(r) * c);
    }
  return out;
}

}  // namespace visatec::silhouette
