#pragma once
// One axis of a clustering space: its bandwidth and, for angles, its period.
#include <cmath>
#include <string>

namespace visatec::cluster {

struct Dimension {
  std::string name;        // for error messages ("theta", "x", ...); may be empty
  double bandwidth = 1.0;  // kernel scale along this axis, in the axis' unit (> 0)
  double period = 0.0;     // 0: not periodic; > 0: values are taken modulo period (2 pi for angles)
};

// `value` modulo `period` in [0, period); unchanged when period is 0.
inline double wrap(double value, double period) {
  if (period <= 0.0) return value;
  double wrapped = value - period * std::floor(value / period);
  return wrapped >= period ? 0.0 : wrapped;  // rounding of value just below 0
}

// The signed difference a - b, for a periodic axis the shortest one, in [-period/2, period/2].
inline double difference(double a, double b, double period) {
  const double d = a - b;
  if (period <= 0.0) return d;
  return d - period * std::round(d / period);
}

}  // namespace visatec::cluster
