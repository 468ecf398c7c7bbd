#include "visatec/silhouette/surface_grid.hpp"

#include <cmath>
#include <stdexcept>

namespace visatec::silhouette {

SurfaceGrid sample_surface(const Solid& geometry, int azimuths, int polars) {
  if (azimuths < 4 || azimuths % 2 != 0 || polars < 3)
    throw std::invalid_argument("sample_surface: azimuths must be even and >= 4, polars >= 3");
  const Eigen::Vector3d lower = geometry.lower(), upper = geometry.upper();
  const Eigen::Vector3d centre = 0.5 * (lower + upper);
  const double outside = 0.5 * (upper - lower).norm() * 1.01;
  constexpr double kStep = 0.00025;  // thinner than any part of the objects
  SurfaceGrid grid{Eigen::ArrayXXd(azimuths, polars), Eigen::ArrayXXd(azimuths, polars),
                   Eigen::ArrayXXd(azimuths, polars)};
  for (int i = 0; i < azimuths; ++i) {
    const double phi1 = 2.0 * M_PI * i / azimuths;
    for (int j = 0; j < polars; ++j) {
      const double phi2 = M_PI * j / (polars - 1);
      const Eigen::Vector3d d(std::sin(phi2) * std::cos(phi1), std::sin(phi2) * std::sin(phi1), std::cos(phi2));
      // March in from outside to the first point inside, then bisect.
      double out = outside, in = -1.0;
      for (double r = outside; r > 0.0; r -= kStep) {
        if (geometry.inside(centre + r * d)) {
          in = r;
          break;
        }
        out = r;
      }
      if (in < 0.0) in = 0.0;  // the centre lies outside the solid: the surface passes through it
      for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (in + out);
        (geometry.inside(centre + mid * d) ? in : out) = mid;
      }
      const Eigen::Vector3d p = centre + in * d;
      grid.x(i, j) = p.x();
      grid.y(i, j) = p.y();
      grid.z(i, j) = p.z();
    }
  }
  return grid;
}

std::array<Eigen::ArrayXXd, 3> periodic_extension(const SurfaceGrid& grid) {
  const int n1 = grid.azimuths(), n2 = grid.polars(), period = 2 * (n2 - 1);
  std::array<Eigen::ArrayXXd, 3> out;
  const Eigen::ArrayXXd* source[3] = {&grid.x, &grid.y, &grid.z};
  for (int c = 0; c < 3; ++c) {
    out[c].resize(n1, period);
    for (int i = 0; i < n1; ++i)
      for (int j = 0; j < period; ++j)
        out[c](i, j) = j < n2 ? (*source[c])(i, j) : (*source[c])((i + n1 / 2) % n1, period - j);
  }
  return out;
}

SurfaceGrid subsampled(const SurfaceGrid& grid, int azimuth_step, int polar_step) {
  if (azimuth_step < 1 || polar_step < 1 || grid.azimuths() % azimuth_step != 0 ||
      (grid.polars() - 1) % polar_step != 0)
    throw std::invalid_argument("subsampled: the steps must divide the grid");
  const int n1 = grid.azimuths() / azimuth_step, n2 = (grid.polars() - 1) / polar_step + 1;
  SurfaceGrid out{Eigen::ArrayXXd(n1, n2), Eigen::ArrayXXd(n1, n2), Eigen::ArrayXXd(n1, n2)};
  for (int j = 0; j < n2; ++j)
    for (int i = 0; i < n1; ++i) {
      out.x(i, j) = grid.x(i * azimuth_step, j * polar_step);
      out.y(i, j) = grid.y(i * azimuth_step, j * polar_step);
      out.z(i, j) = grid.z(i * azimuth_step, j * polar_step);
    }
  return out;
}

std::pair<int, int> subsampling_steps(const SurfaceGrid& grid, int samples_per_turn) {
  const auto largest_step = [](int n, int keep) {
    int best = 1;
    for (int step = 1; step <= n; ++step)
      if (n % step == 0 && n / step >= keep) best = step;
    return best;
  };
  return {largest_step(grid.azimuths(), samples_per_turn),
          largest_step(grid.polars() - 1, std::max(2, samples_per_turn / 2))};
}

SurfaceGrid restrict_extension(const std::array<Eigen::ArrayXXd, 3>& extension, int polars) {
  return {extension[0].leftCols(polars), extension[1].leftCols(polars), extension[2].leftCols(polars)};
}

}  // namespace visatec::silhouette
