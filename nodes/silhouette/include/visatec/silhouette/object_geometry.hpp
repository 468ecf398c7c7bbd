#pragma once
// The solid geometry of the sim objects (sim/scenes/objects/*.inc) as plain
// primitives, in the object frame (metres, z up, lying on z = 0), for the
// surface models. The numbers are the .inc files' own; the test
// "surface model covers the rendered silhouette" renders each object with
// POV-Ray and checks the model's projection against it, so the two cannot drift
// apart unnoticed. Cuts that never reach the outline (the outlets' recesses,
// the feet's bolt holes) are left out: a silhouette cannot see them.
//
// An object is one or more parts, each a union of primitives that is
// star-shaped about the centre of its bounds and sampled as one closed surface
// (surface_grid.hpp): a thin part sticking out of the body (the socket's cable,
// the motor's shaft) is a part of its own, since rays from the body's centre
// would meet it in only a few directions.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace visatec::silhouette {

struct Box {
  Eigen::Vector3d lower, upper;
};
struct Cylinder {
  Eigen::Vector3d a, b;  // axis end points
  double radius = 0.0;
};
// POV-Ray's superellipsoid {<e, n>} scaled by `scale` and moved to `centre`:
// (|x|^(2/e) + |y|^(2/e))^(e/n) + |z|^(2/n) <= 1 in the unit frame.
struct Superellipsoid {
  double e = 1.0, n = 1.0;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
};
// A gable: the prism |y| <= half_width (1 - (z - base) / height), base <= z <=
// base + height, for |x| <= half_length (the milk carton's top).
struct Gable {
  double half_length = 0.0, half_width = 0.0, base = 0.0, height = 0.0;
};

struct Solid {
  std::string name;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Superellipsoid> superellipsoids;
  std::vector<Gable> gables;

  // The grid this part is sampled on; 0: the model's.
  int azimuths = 0, polars = 0;

  bool inside(const Eigen::Vector3d& point) const;  // in the union of the primitives
  // Axis-aligned bounds of the union.
  Eigen::Vector3d lower() const;
  Eigen::Vector3d upper() const;
};

struct ObjectGeometry {
  std::string name;
  std::vector<Solid> parts;  // the body first

  bool inside(const Eigen::Vector3d& point) const;
  Eigen::Vector3d lower() const;
  Eigen::Vector3d upper() const;
};

// The primitives as POV-Ray SDL, one union without texture: rendered beside
// the .inc's object it shows whether the numbers here are still the scene's.
std::string povray_sdl(const ObjectGeometry& geometry);

// "power_socket", "motor_housing", "milk_carton" (the knowledge area's sim
// objects). Throws std::invalid_argument naming the object otherwise.
const ObjectGeometry& object_geometry(const std::string& object);
const std::vector<std::string>& object_names();

}  // namespace visatec::silhouette
