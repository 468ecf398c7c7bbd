#pragma once
// A sim object's surface model with its low-pass approximations (seed 4.4.2):
// the sampled grid, its quaternionic Fourier spectrum on the periodic
// extension, and the inverse transforms at the requested phase-vector counts,
// computed once when the model is made and kept in memory, since the pose loop
// visits them over and over.
#include <string>
#include <vector>

#include "visatec/silhouette/surface_grid.hpp"
#include "visatec/silhouette/twist_transforms.hpp"

namespace visatec::silhouette {

// The seed's approximation levels (fig. 4.13, table 4.2).
const std::vector<int>& seed_levels();  // 1, 5, 10, 15, 20, 30

// The low-pass surface at `phase_vectors` (twist_transforms.hpp), through the
// quaternionic transform of the periodic extension.
SurfaceGrid low_pass(const SurfaceGrid& samples, int phase_vectors);

class SurfaceModel {
 public:
  // `levels`: phase-vector counts, each > 0; kAllPhaseVectors is the samples.
  SurfaceModel(std::string object, SurfaceGrid samples, std::vector<int> levels);
  // The object's geometry (object_geometry.hpp) sampled and approximated.
  static SurfaceModel of_object(const std::string& object, std::vector<int> levels = seed_levels(),
                                int azimuths = 288, int polars = 73);

  const std::string& object() const { return object_; }
  const SurfaceGrid& samples() const { return samples_; }
  const std::vector<int>& levels() const { return levels_; }
  // The approximation at levels()[index].
  const SurfaceGrid& level(std::size_t index) const { return approximations_.at(index); }
  // The approximation with `phase_vectors`, computed now if it is not one of levels().
  SurfaceGrid at(int phase_vectors) const;

 private:
  std::string object_;
  SurfaceGrid samples_;
  QuaternionSpectrum spectrum_;
  std::vector<int> levels_;
  std::vector<SurfaceGrid> approximations_;
};

}  // namespace visatec::silhouette
