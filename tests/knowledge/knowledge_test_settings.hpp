#pragma once
// Small, fast training settings for the tests: few views, small images, no
// antialiasing (POV-Ray's start-up dominates).
#include <cmath>

#include "visatec/knowledge/training.hpp"

namespace visatec::test {

inline knowledge::TrainingSettings small_training(const std::filesystem::path& folder, int width = 96,
                                                  int height = 72) {
  knowledge::TrainingSettings s;
  s.knowledge = folder;
  s.scene = std::filesystem::path(VISATEC_SOURCE_DIR) / "sim/scenes/workplace.pov";
  s.camera = CameraModel::from_fov(width, height, 40.0 * M_PI / 180.0);
  s.grid.theta_to = 20.0 * M_PI / 180.0;
  s.grid.theta_step = 20.0 * M_PI / 180.0;
  s.grid.phi_to = 90.0 * M_PI / 180.0;
  s.grid.phi_step = 90.0 * M_PI / 180.0;
  s.grid.distance = 0.35;
  s.render.antialias_depth = 0;
  s.render.threads = 1;
  return s;
}

}  // namespace visatec::test
