#pragma once
// A surface sampled on a regular (phi1, phi2) grid (seed 4.4.1, eq. 4.12: three
// 2D functions f1, f2, f3, one per coordinate). phi1 is the azimuth about the
// object's z axis (periodic, `azimuths` samples), phi2 the polar angle from the
// +z pole to the -z pole, both poles included (`polars` samples). Point (i, j)
// is the object's outer surface seen from its centre in the direction (phi1_i,
// phi2_j): the object as a closed, star-shaped surface, which is all a
// silhouette can show.
#include <array>
#include <utility>

#include <Eigen/Core>

#include "visatec/silhouette/object_geometry.hpp"

namespace visatec::silhouette {

struct SurfaceGrid {
  Eigen::ArrayXXd x, y, z;  // rows: azimuth index i, columns: polar index j

  int azimuths() const { return int(x.rows()); }
  int polars() const { return int(x.cols()); }
  Eigen::Vector3d point(int i, int j) const { return {x(i, j), y(i, j), z(i, j)}; }
};

// Ray casting from the centre of the part's bounds: the outermost point of
// the solid in each direction, to 0.01 mm. `azimuths` must be even (the
// periodic extension below pairs azimuth i with i + azimuths / 2), >= 4;
// `polars` >= 3.
SurfaceGrid sample_surface(const Solid& part, int azimuths = 72, int polars = 37);

// Every `azimuth_step`-th azimuth and `polar_step`-th polar sample, poles
// kept; the steps must divide azimuths and polars - 1. A low-pass surface with
// K phase vectors is smooth on the scale of 1 / (4 K) of a turn, so it needs
// no more samples than that to be drawn (silhouette_pose.cpp's coarse levels).
SurfaceGrid subsampled(const SurfaceGrid& grid, int azimuth_step, int polar_step);
// The largest steps that divide the grid and keep at least `samples_per_turn`
// azimuths (and half as many polar intervals).
std::pair<int, int> subsampling_steps(const SurfaceGrid& grid, int samples_per_turn);

// The grid as a function on the torus, periodic in both directions (what the
// 2D transforms need): the polar index runs on over the -z pole and back up
// the far side, j' = 2 (polars - 1) - j at azimuth i + azimuths / 2. So every
// surface point appears twice and the function is continuous across both
// poles. Size azimuths x 2 (polars - 1), one array per coordinate.
std::array<Eigen::ArrayXXd, 3> periodic_extension(const SurfaceGrid& grid);
// The first `polars` columns back as a grid.
SurfaceGrid restrict_extension(const std::array<Eigen::ArrayXXd, 3>& extension, int polars);

}  // namespace visatec::silhouette
