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

SurfaceModel::SurfaceModel(std::string object, SurfaceGrid samples, std::vector<int> levels)
    : object_(std::move(object)), samples_(std::move(samples)), levels_(std::move(levels)) {
  for (int level : levels_)
    if (level <= 0) throw std::invalid_argument("surface model levels must be positive phase-vector counts");
  spectrum_ = quaternion_fourier_transform(periodic_extension(samples_));
  for (int level : levels_) approximations_.push_back(inverse_at(spectrum_, samples_.polars(), level));
}

SurfaceModel SurfaceModel::of_object(const std::string& object, std::vector<int> levels, int azimuths, int polars) {
  return SurfaceModel(object, sample_surface(object_geometry(object), azimuths, polars), std::move(levels));
}

SurfaceGrid SurfaceModel::at(int phase_vectors) const {
  for (std::size_t i = 0; i < levels_.size(); ++i)
    if (levels_[i] == phase_vectors) return approximations_[i];
  return inverse_at(spectrum_, samples_.polars(), phase_vectors);
}

}  // namespace visatec::silhouette
