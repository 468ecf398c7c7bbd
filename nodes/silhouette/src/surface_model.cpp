#include "visatec/silhouette/surface_model.hpp"

#include <stdexcept>

namespace visatec::silhouette {
namespace {

SurfaceGrid inverse_at(const QuaternionSpectrum& spectrum, int polars, int phase_vectors) {
  return restrict_extension(inverse_quaternion_fourier_transform(spectrum, phase_vectors), polars);
}

}  // namespace

const std::vector<int>& seed_levels() {
  static const std::vector<int> levels = {1, 5, 10, 15, 20, 30};
  return levels;
}

SurfaceGrid low_pass(const SurfaceGrid& samples, int phase_vectors) {
  return inverse_at(quaternion_fourier_transform(periodic_extension(samples)), samples.polars(), phase_vectors);
}

SurfaceModel::SurfaceModel(std::string object, Surfaces samples, std::vector<int> levels)
    : object_(std::move(object)), samples_(std::move(samples)), levels_(std::move(levels)) {
  if (samples_.empty()) throw std::invalid_argument("a surface model needs at least one surface");
  for (int level : levels_)
    if (level <= 0) throw std::invalid_argument("surface model levels must be positive phase-vector counts");
  for (const SurfaceGrid& grid : samples_) spectra_.push_back(quaternion_fourier_transform(periodic_extension(grid)));
  for (int level : levels_) approximations_.push_back(at(level));
}

SurfaceModel SurfaceModel::of_object(const std::string& object, std::vector<int> levels, int azimuths, int polars) {
  Surfaces parts;
  for (const Solid& part : object_geometry(object).parts)
    parts.push_back(sample_surface(part, part.azimuths > 0 ? part.azimuths : azimuths,
                                   part.polars > 0 ? part.polars : polars));
  return SurfaceModel(object, std::move(parts), std::move(levels));
}

Surfaces SurfaceModel::at(int phase_vectors) const {
  for (std::size_t i = 0; i < approximations_.size(); ++i)
    if (levels_[i] == phase_vectors) return approximations_[i];
  Surfaces out;
  for (std::size_t k = 0; k < samples_.size(); ++k)
    out.push_back(inverse_at(spectra_[k], samples_[k].polars(), phase_vectors));
  return out;
}

}  // namespace visatec::silhouette
