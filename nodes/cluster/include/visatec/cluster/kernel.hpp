#pragma once
// Mean-shift kernels, named by the window that weights the votes in one step
// (Cheng 1995): a step moves a point to the window-weighted mean of the votes
// around it, which is gradient ascent on the density estimated with the
// window's "shadow" kernel. All are radial in bandwidth-scaled distance r.
//
//   kernel        window g(r^2) (r < support)   density climbed k(r^2) (shadow)
//   flat          1                (r < 1)      Epanechnikov 1 - r^2   (r < 1)
//   epanechnikov  1 - r^2          (r < 1)      biweight (1 - r^2)^2   (r < 1)
//   gaussian      exp(-r^2/2)      (r < cutoff) Gaussian exp(-r^2/2)   (r < cutoff)
//
// Profiles are scaled so that k(0) = 1: a density value is then a count of
// votes "at" a point, independent of the units and of the number of dimensions.
#include <cmath>
#include <string_view>

namespace visatec::cluster {

enum class Kernel { flat, epanechnikov, gaussian };

std::string_view kernel_name(Kernel kernel);

// The radius (in bandwidths) beyond which a vote has no influence.
inline double support_radius(Kernel kernel, double gaussian_cutoff) {
  return kernel == Kernel::gaussian ? gaussian_cutoff : 1.0;
}

// g: the weight of a vote at squared scaled distance r2 < support^2 in one step.
inline double window_weight(Kernel kernel, double r2) {
  switch (kernel) {
    case Kernel::flat: return 1.0;
    case Kernel::epanechnikov: return 1.0 - r2;
    case Kernel::gaussian: return std::exp(-0.5 * r2);
  }
  return 0.0;
}

// k: the density profile the iteration climbs, k(0) = 1, zero beyond the support.
inline double density_profile(Kernel kernel, double r2, double gaussian_cutoff) {
  switch (kernel) {
    case Kernel::flat: return r2 < 1.0 ? 1.0 - r2 : 0.0;
    case Kernel::epanechnikov: return r2 < 1.0 ? (1.0 - r2) * (1.0 - r2) : 0.0;
    case Kernel::gaussian: return r2 < gaussian_cutoff * gaussian_cutoff ? std::exp(-0.5 * r2) : 0.0;
  }
  return 0.0;
}

}  // namespace visatec::cluster
