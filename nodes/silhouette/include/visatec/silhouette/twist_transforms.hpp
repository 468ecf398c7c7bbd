#pragma once
// The low-pass twist representation of a sampled surface (seed 4.4.1-4.4.2):
// 2D discrete Fourier, Hartley and quaternionic Fourier transforms of a
// periodic N1 x N2 sample array, and their inverses truncated to the low
// frequencies. The coefficients are the seed's phase vectors; "K phase
// vectors" keeps the frequencies with |k1| <= K and |k2| <= K (signed, k and
// k - N the same), so K = 0 is the mean, K = 1 the first harmonic ellipsoid-like
// shape, K >= N / 2 everything.
//
// Conventions: forward transforms unnormalised, F(k) = sum_n f(n) e^{-2 pi i
// (k1 n1 / N1 + k2 n2 / N2)}; inverses divide by N1 N2. The fast forms use
// FFTW (planning is serialised, execution is thread-safe); the direct forms
// evaluate the inverse sum over the kept phase vectors at every sample, as the
// seed's table 4.2 timed them.
#include <array>

#include <Eigen/Core>

namespace visatec::silhouette {

constexpr int kAllPhaseVectors = 1 << 20;

// Whether frequency index k of an axis of n samples is kept at `phase_vectors`.
bool kept_frequency(int k, int n, int phase_vectors);

Eigen::ArrayXXcd fourier_transform(const Eigen::ArrayXXd& samples);
Eigen::ArrayXXd inverse_fourier_transform(const Eigen::ArrayXXcd& spectrum, int phase_vectors = kAllPhaseVectors);

// The 2D Hartley transform H(k) = sum_n f(n) cas(2 pi (k1 n1 / N1 + k2 n2 / N2)),
// cas = cos + sin: real in, real out, its own inverse up to 1 / N. Computed
// from FFTW's separable DHT (cas(a) cas(b)) by the four-term identity.
Eigen::ArrayXXd hartley_transform(const Eigen::ArrayXXd& samples);
Eigen::ArrayXXd inverse_hartley_transform(const Eigen::ArrayXXd& spectrum, int phase_vectors = kAllPhaseVectors);
// F(k) = (H(k) + H(-k)) / 2 - i (H(k) - H(-k)) / 2.
Eigen::ArrayXXcd fourier_from_hartley(const Eigen::ArrayXXd& hartley);

// The left-sided quaternionic Fourier transform of the pure quaternion
// q = f1 i + f2 j + f3 k (eq. 4.14) with the unit pure quaternion `axis` l in
// place of the imaginary unit: p(k) = sum_n exp(-2 pi l (k1 n1 / N1 + k2 n2 /
// N2)) q(n). One quaternion array (w, x, y, z parts) for the three coordinates.
struct QuaternionSpectrum {
  Eigen::ArrayXXd w, x, y, z;
  Eigen::Vector3d axis;
};
Eigen::Vector3d default_quaternion_axis();  // (i + j + k) / sqrt(3)
// Fast form: q splits into two l-complex signals, q = A + B m with m
// orthogonal to l (symplectic decomposition), each an ordinary complex FFT.
QuaternionSpectrum quaternion_fourier_transform(const std::array<Eigen::ArrayXXd, 3>& samples,
                                                const Eigen::Vector3d& axis = default_quaternion_axis());
// The vector part of the inverse (the scalar part is zero for a pure input and
// a symmetric frequency mask).
std::array<Eigen::ArrayXXd, 3> inverse_quaternion_fourier_transform(const QuaternionSpectrum& spectrum,
                                                                    int phase_vectors = kAllPhaseVectors);
// Quaternion arithmetic straight from eq. 4.14, O(N^2): the reference for tests.
QuaternionSpectrum direct_quaternion_fourier_transform(const std::array<Eigen::ArrayXXd, 3>& samples,
                                                       const Eigen::Vector3d& axis = default_quaternion_axis());

// The direct inverse sums (seed table 4.2), O(N (2K + 1)^2).
Eigen::ArrayXXd direct_inverse_fourier_transform(const Eigen::ArrayXXcd& spectrum, int phase_vectors);
Eigen::ArrayXXd direct_inverse_hartley_transform(const Eigen::ArrayXXd& spectrum, int phase_vectors);
std::array<Eigen::ArrayXXd, 3> direct_inverse_quaternion_fourier_transform(const QuaternionSpectrum& spectrum,
                                                                           int phase_vectors);

}  // namespace visatec::silhouette
