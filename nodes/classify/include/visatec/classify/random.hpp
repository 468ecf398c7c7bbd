#pragma once
// A seeded random source whose sequence is the same on every platform: the
// standard distributions are implementation-defined, so uniform and normal
// numbers are drawn here from the raw 64-bit engine.
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace visatec::classify {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // [0, 1) with 53 random bits.
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double low, double high) { return low + (high - low) * uniform(); }
  // [0, n); the modulo bias is below 2^-40 for the sizes used here.
  std::size_t index(std::size_t n) { return std::size_t(engine_() % n); }
  // Box-Muller, one value per call.
  double normal() {
    const double u = 1.0 - uniform();  // (0, 1]
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * uniform());
  }
  template <class T>
  void shuffle(std::vector<T>& items) {
    for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[index(i)]);
  }
  // A seed for an independent stream (a restart, a split).
  std::uint64_t split() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace visatec::classify
