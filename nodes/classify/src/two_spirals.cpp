#include "visatec/classify/two_spirals.hpp"

#include <cmath>

namespace visatec::classify {

Dataset two_spirals() {
  Dataset d;
  d.feature_names = {"x", "y"};
  d.class_names = {"spiral_1", "spiral_2"};
  d.features.resize(194, 2);
  d.labels.resize(194);
  for (int i = 0; i < 97; ++i) {
    const double angle = i * M_PI / 16.0, radius = 6.5 * (104 - i) / 104.0;
    const double x = radius * std::sin(angle), y = radius * std::cos(angle);
    d.features.row(2 * i) << x, y;
    d.labels(2 * i) = 0;
    d.features.row(2 * i + 1) << -x, -y;
    d.labels(2 * i + 1) = 1;
  }
  return d;
}

}  // namespace visatec::classify
