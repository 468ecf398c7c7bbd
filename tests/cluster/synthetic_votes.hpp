#pragma once
// Deterministic synthetic votes for the mean-shift tests: Gaussian blobs and
// uniform clutter from a splitmix64 stream (the same numbers on every platform,
// unlike std::normal_distribution).
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace visatec::cluster::testing {

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * double(next() >> 11) * 0x1.0p-53; }
  double normal() {  // Box-Muller
    const double u = uniform(0x1.0p-53, 1.0), v = uniform(0.0, 1.0);
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }

 private:
  std::uint64_t state_;
};

struct Blob {
  Eigen::VectorXd centre;
  Eigen::VectorXd sigma;  // per axis
  int count;
};

// Rows: the blobs' votes in order, then `clutter` uniform votes in [lo, hi).
inline Eigen::MatrixXd make_votes(const std::vector<Blob>& blobs, int clutter, const Eigen::VectorXd& lo,
                                  const Eigen::VectorXd& hi, std::uint64_t seed) {
  Random random(seed);
  int total = clutter;
  for (const Blob& b : blobs) total += b.count;
  const Eigen::Index dims = lo.size();
  Eigen::MatrixXd votes(total, dims);
  int row = 0;
  for (const Blob& b : blobs)
    for (int k = 0; k < b.count; ++k, ++row)
      for (Eigen::Index d = 0; d < dims; ++d) votes(row, d) = b.centre[d] + b.sigma[d] * random.normal();
  for (int k = 0; k < clutter; ++k, ++row)
    for (Eigen::Index d = 0; d < dims; ++d) votes(row, d) = random.uniform(lo[d], hi[d]);
  return votes;
}

}  // namespace visatec::cluster::testing
