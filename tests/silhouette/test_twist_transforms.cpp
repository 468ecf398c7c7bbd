// The 2D Fourier, Hartley and quaternionic Fourier transforms of seed 4.4.1:
// each inverse at full bandwidth gives the samples back, the transforms agree
// where they must, the fast and the direct forms agree, and a pure harmonic
// lands on its own frequency.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "visatec/silhouette/twist_transforms.hpp"

using namespace visatec::silhouette;
using Eigen::ArrayXXd;

namespace {

ArrayXXd random_samples(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ArrayXXd a(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) a(i, j) = u(rng);
  return a;
}

std::array<ArrayXXd, 3> random_surface(int rows, int cols) {
  return {random_samples(rows, cols, 1), random_samples(rows, cols, 2), random_samples(rows, cols, 3)};
}

}  // namespace

TEST_CASE("the inverse transforms at full bandwidth reproduce the samples") {
  const ArrayXXd f = random_samples(12, 9, 7);
  CHECK((inverse_fourier_transform(fourier_transform(f)) - f).abs().maxCoeff() < 1e-12);
  CHECK((inverse_hartley_transform(hartley_transform(f)) - f).abs().maxCoeff() < 1e-12);
  const auto q = random_surface(12, 9);
  const auto back = inverse_quaternion_fourier_transform(quaternion_fourier_transform(q));
  for (int c = 0; c < 3; ++c) CHECK((back[c] - q[c]).abs().maxCoeff() < 1e-12);
}

TEST_CASE("the Fourier transform recovered from the Hartley transform is the FFT") {
  const ArrayXXd f = random_samples(10, 7, 11);
  CHECK((fourier_from_hartley(hartley_transform(f)) - fourier_transform(f)).abs().maxCoeff() < 1e-11);
  // And the Hartley transform is Re F - Im F.
  const Eigen::ArrayXXcd spectrum = fourier_transform(f);
  CHECK((hartley_transform(f) - (spectrum.real() - spectrum.imag())).abs().maxCoeff() < 1e-11);
}

TEST_CASE("the fast quaternionic transform is eq. 4.14 in quaternion arithmetic") {
  const auto q = random_surface(6, 5);
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -1.0, 0.5).normalized();
  const QuaternionSpectrum fast = quaternion_fourier_transform(q, axis);
  const QuaternionSpectrum direct = direct_quaternion_fourier_transform(q, axis);
  CHECK((fast.w - direct.w).abs().maxCoeff() < 1e-11);
  CHECK((fast.x - direct.x).abs().maxCoeff() < 1e-11);
  CHECK((fast.y - direct.y).abs().maxCoeff() < 1e-11);
  CHECK((fast.z - direct.z).abs().maxCoeff() < 1e-11);
}

TEST_CASE("low-pass inverses: fast and direct forms agree, and the three transforms give one surface") {
  const auto q = random_surface(14, 10);
  for (int phase_vectors : {0, 1, 3}) {
    const ArrayXXd fourier = inverse_fourier_transform(fourier_transform(q[1]), phase_vectors);
    CHECK((direct_inverse_fourier_transform(fourier_transform(q[1]), phase_vectors) - fourier).abs().maxCoeff() < 1e-12);
    const ArrayXXd hartley = inverse_hartley_transform(hartley_transform(q[1]), phase_vectors);
    CHECK((hartley - fourier).abs().maxCoeff() < 1e-12);
    CHECK((direct_inverse_hartley_transform(hartley_transform(q[1]), phase_vectors) - fourier).abs().maxCoeff() < 1e-12);
    const QuaternionSpectrum p = quaternion_fourier_transform(q);
    const auto quaternion = inverse_quaternion_fourier_transform(p, phase_vectors);
    const auto direct = direct_inverse_quaternion_fourier_transform(p, phase_vectors);
    for (int c = 0; c < 3; ++c) {
      CHECK((quaternion[c] - inverse_fourier_transform(fourier_transform(q[c]), phase_vectors)).abs().maxCoeff() < 1e-12);
      CHECK((direct[c] - quaternion[c]).abs().maxCoeff() < 1e-12);
    }
  }
}

TEST_CASE("a pure harmonic is one pair of phase vectors: kept from its frequency on, gone below") {
  const int rows = 16, cols = 8;
  ArrayXXd f(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) f(i, j) = 1.0 + std::cos(2.0 * M_PI * (3.0 * i / rows + 1.0 * j / cols));
  const Eigen::ArrayXXcd spectrum = fourier_transform(f);
  CHECK(std::abs(spectrum(0, 0) - double(rows * cols)) < 1e-9);
  CHECK(std::abs(spectrum(3, 1) - 0.5 * rows * cols) < 1e-9);
  CHECK(std::abs(spectrum(rows - 3, cols - 1) - 0.5 * rows * cols) < 1e-9);
  CHECK((inverse_fourier_transform(spectrum, 2) - 1.0).abs().maxCoeff() < 1e-12);
  CHECK((inverse_fourier_transform(spectrum, 3) - f).abs().maxCoeff() < 1e-12);
  CHECK(kept_frequency(rows - 3, rows, 3));
  CHECK_FALSE(kept_frequency(rows - 3, rows, 2));
}
