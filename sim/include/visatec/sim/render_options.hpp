#pragma once
// How the virtual camera renders: which povray, lights A and B (seed 6.2.3),
// fixed antialiasing (no jitter, so renders are deterministic), extra SDL
// declarations the scene may read.
#include <chrono>
#include <filesystem>
#include <map>
#include <string>

#include <Eigen/Core>

namespace visatec::sim {

struct Light {
  bool on = true;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world, metres
  double intensity = 1.0;                               // grey level of the light's colour
};

struct RenderOptions {
  std::filesystem::path povray = "povray";  // a name is looked up in PATH
  // Seed fig. 6.5: two lamps beside the robot, above the workplace. "Light 1"
  // is A and B on, "light 2" is A on and B off.
  Light light_a{true, {-0.6, -0.4, 1.2}, 0.8};
  Light light_b{true, {0.6, -0.4, 1.2}, 0.6};
  // Antialiasing: POV-Ray method 1, depth^2 extra samples in a regular grid
  // around each pixel centre whose colour differs from a neighbour by at least
  // `antialias_threshold` (0: every pixel). depth 0: one ray a pixel.
  int antialias_depth = 3;
  double antialias_threshold = 0.0;
  int threads = 0;  // 0: povray's default (one per core)
  // `#declare NAME = VALUE;` written before the scene is included.
  std::map<std::string, double> declarations;
  // An unresponsive povray is killed after this long.
  std::chrono::seconds timeout{600};
  bool keep_temporary_files = false;  // for debugging: the render folder is logged and kept
};

}  // namespace visatec::sim
