#pragma once
// A sim object's surface model with its low-pass approximations (seed 4.4.2):
// per part (object_geometry.hpp) the sampled grid, its quaternionic Fourier
// spectrum on the periodic extension, and the inverse transforms at the
// requested phase-vector counts, computed once when the model is made and kept
// in memory, since the pose loop visits them over and over.
#include <string>
#include <vector>

#include "visatec/silhouette/surface_grid.hpp"
#include "visatec/silhouette/twist_transforms.hpp"

namespace visatec::silhouette {

// A model's surface: one closed grid per part.
using Surfaces = std::vector<SurfaceGrid>;

// The seed's approximation levels (fig. 4.13, table 4.2).
const std::vector<int>& seed_levels();  // 1, 5, 10, 15, 20, 30

// The low-pass surface at `phase_vectors` (twist_transforms.hpp), through the
// quaternionic transform of the periodic extension.
SurfaceGrid low_pass(const SurfaceGrid& samples, int phase_vectors);

class SurfaceModel {
 public:
  // `levels`: phase-vector counts, each > 0; kAllPhaseVectors is the samples.
  SurfaceModel(std::string object, Surfaces samples, std::vector<int> levels);
  // The object's geometry (object_geometry.hpp) sampled and approximated; the
  // grid size is the body's, parts with their own size keep it.
  static SurfaceModel of_object(const std::string& object, std::vector<int> levels = seed_levels(),
                                int azimuths = 288, int polars = 73);

  const std::string& object() const { return object_; }
  const Surfaces& samples() const { return samples_; }
  const std::vector<int>& levels() const { return levels_; }
  // The approximation at levels()[index].
  const Surfaces& level(std::size_t index) const { return approximations_.at(index); }
  // The approximation with `phase_vectors`, computed now if it is not one of levels().
  Surfaces at(int phase_vectors) const;

 private:
  std::string object_;
  Surfaces samples_;
  std::vector<QuaternionSpectrum> spectra_;
  std::vector<int> levels_;
  std::vector<Surfaces> approximations_;
};

}  // namespace visatec::silhouette
