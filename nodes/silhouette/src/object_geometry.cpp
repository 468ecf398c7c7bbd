#include "visatec/silhouette/object_geometry.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace visatec::silhouette {
namespace {

using Eigen::Vector3d;

bool inside_box(const Box& b, const Vector3d& p) {
  return (p.array() >= b.lower.array()).all() && (p.array() <= b.upper.array()).all();
}

bool inside_cylinder(const Cylinder& c, const Vector3d& p) {
  const Vector3d axis = c.b - c.a;
  const double t = (p - c.a).dot(axis) / axis.squaredNorm();
  if (t < 0.0 || t > 1.0) return false;
  return (p - c.a - t * axis).squaredNorm() <= c.radius * c.radius;
}

bool inside_superellipsoid(const Superellipsoid& s, const Vector3d& p) {
  const Vector3d u = ((p - s.centre).array() / s.scale.array()).abs();
  if ((u.array() > 1.0).any()) return false;
  const double xy = std::pow(std::pow(u.x(), 2.0 / s.e) + std::pow(u.y(), 2.0 / s.e), s.e / s.n);
  return xy + std::pow(u.z(), 2.0 / s.n) <= 1.0;
}

bool inside_gable(const Gable& g, const Vector3d& p) {
  if (std::abs(p.x()) > g.half_length || p.z() < g.base || p.z() > g.base + g.height) return false;
  return std::abs(p.y()) <= g.half_width * (1.0 - (p.z() - g.base) / g.height);
}

// sim/scenes/objects/power_socket.inc: the superellipsoid body and the cable
// entry; the outlets are cut into the top and the clips sit below its rim.
ObjectGeometry power_socket() {
  Solid body;
  body.name = "body";
  body.superellipsoids.push_back({0.25, 0.25, {0.075, 0.0375, 0.0175}, {0, 0, 0.0175}});
  Solid cable;
  cable.name = "cable";
  cable.cylinders.push_back({{-0.075, 0, 0.012}, {-0.11, 0, 0.012}, 0.005});
  cable.azimuths = 36, cable.polars = 19;
  return {"power_socket", {body, cable}};
}

// sim/scenes/objects/motor_housing.inc.
ObjectGeometry motor_housing() {
  Solid g;
  g.name = "body";
  const double axis_z = 0.058;
  g.cylinders.push_back({{-0.07, 0, axis_z}, {0.07, 0, axis_z}, 0.045});
  for (int fin = 0; fin < 12; ++fin)
    g.cylinders.push_back({{-0.066 + fin * 0.012, 0, axis_z}, {-0.062 + fin * 0.012, 0, axis_z}, 0.05});
  g.cylinders.push_back({{-0.08, 0, axis_z}, {-0.07, 0, axis_z}, 0.042});
  g.cylinders.push_back({{0.07, 0, axis_z}, {0.08, 0, axis_z}, 0.042});
  g.cylinders.push_back({{0.08, 0, axis_z}, {0.09, 0, axis_z}, 0.016});
  g.boxes.push_back({{-0.06, -0.055, 0}, {0.06, 0.055, 0.008}});
  g.boxes.push_back({{-0.05, -0.03, 0.006}, {0.05, 0.03, axis_z}});
  g.boxes.push_back({{-0.025, -0.028, axis_z + 0.04}, {0.025, 0.028, axis_z + 0.062}});
  for (int screw = 0; screw < 4; ++screw) {
    const Vector3d at(-0.019 + 0.038 * (screw % 2), -0.022 + 0.044 * (screw / 2), axis_z + 0.062);
    g.cylinders.push_back({at, at + Vector3d(0, 0, 0.003), 0.003});
  }
  Solid shaft;
  shaft.name = "shaft";
  shaft.cylinders.push_back({{0.09, 0, axis_z}, {0.115, 0, axis_z}, 0.007});
  shaft.azimuths = 36, shaft.polars = 19;
  return {"motor_housing", {g, shaft}};
}

// sim/scenes/objects/milk_carton.inc: body, gable top and the sealed fin; the
// printed logo and date stripe stand off the faces by under half a millimetre.
ObjectGeometry milk_carton() {
  Solid g;
  g.name = "carton";
  const double width = 0.07, body = 0.195;
  g.boxes.push_back({{-width / 2, -width / 2, 0}, {width / 2, width / 2, body}});
  g.gables.push_back({width / 2, width / 2, body, 0.045});
  g.boxes.push_back({{-width / 2, -0.002, body + 0.044}, {width / 2, 0.002, body + 0.056}});
  return {"milk_carton", {g}};
}

}  // namespace

bool Solid::inside(const Vector3d& p) const {
  for (const auto& b : boxes)
    if (inside_box(b, p)) return true;
  for (const auto& c : cylinders)
    if (inside_cylinder(c, p)) return true;
  for (const auto& s : superellipsoids)
    if (inside_superellipsoid(s, p)) return true;
  for (const auto& gable : gables)
    if (inside_gable(gable, p)) return true;
  return false;
}

Vector3d Solid::lower() const {
  Vector3d lo = Vector3d::Constant(INFINITY);
  for (const auto& b : boxes) lo = lo.cwiseMin(b.lower);
  for (const auto& c : cylinders) lo = lo.cwiseMin(c.a.cwiseMin(c.b) - Vector3d::Constant(c.radius));
  for (const auto& s : superellipsoids) lo = lo.cwiseMin(s.centre - s.scale);
  for (const auto& g : gables) lo = lo.cwiseMin(Vector3d(-g.half_length, -g.half_width, g.base));
  return lo;
}

Vector3d Solid::upper() const {
  Vector3d hi = Vector3d::Constant(-INFINITY);
  for (const auto& b : boxes) hi = hi.cwiseMax(b.upper);
  for (const auto& c : cylinders) hi = hi.cwiseMax(c.a.cwiseMax(c.b) + Vector3d::Constant(c.radius));
  for (const auto& s : superellipsoids) hi = hi.cwiseMax(s.centre + s.scale);
  for (const auto& g : gables) hi = hi.cwiseMax(Vector3d(g.half_length, g.half_width, g.base + g.height));
  return hi;
}

bool ObjectGeometry::inside(const Vector3d& p) const {
  for (const auto& part : parts)
    if (part.inside(p)) return true;
  return false;
}

Vector3d ObjectGeometry::lower() const {
  Vector3d lo = Vector3d::Constant(INFINITY);
  for (const auto& part : parts) lo = lo.cwiseMin(part.lower());
  return lo;
}

Vector3d ObjectGeometry::upper() const {
  Vector3d hi = Vector3d::Constant(-INFINITY);
  for (const auto& part : parts) hi = hi.cwiseMax(part.upper());
  return hi;
}

std::string povray_sdl(const ObjectGeometry& geometry) {
  std::ostringstream out;
  out.precision(17);
  const auto v = [&out](const Vector3d& p) -> std::ostringstream& {
    out << "<" << p.x() << ", " << p.y() << ", " << p.z() << ">";
    return out;
  };
  out << "union {\n";
  for (const Solid& part : geometry.parts) {
    for (const auto& b : part.boxes) {
      out << "  box { ", v(b.lower) << ", ", v(b.upper) << " }\n";
    }
    for (const auto& c : part.cylinders) {
      out << "  cylinder { ", v(c.a) << ", ", v(c.b) << ", " << c.radius << " }\n";
    }
    for (const auto& e : part.superellipsoids) {
      out << "  superellipsoid { <" << e.e << ", " << e.n << "> scale ", v(e.scale) << " translate ", v(e.centre)
                                                                                           << " }\n";
    }
    for (const auto& g : part.gables)
      out << "  prism { linear_sweep linear_spline " << -g.half_length << ", " << g.half_length << ", 4, <"
          << -g.half_width << ", 0>, <" << g.half_width << ", 0>, <0, " << g.height << ">, <" << -g.half_width
          << ", 0> rotate <0, 0, 90> translate <0, 0, " << g.base << "> }\n";
  }
  out << "}\n";
  return out.str();
}

const std::vector<std::string>& object_names() {
  static const std::vector<std::string> names = {"power_socket", "motor_housing", "milk_carton"};
  return names;
}

const ObjectGeometry& object_geometry(const std::string& object) {
  static const std::vector<ObjectGeometry> all = {power_socket(), motor_housing(), milk_carton()};
  for (const auto& g : all)
    if (g.name == object) return g;
  throw std::invalid_argument("no surface model for the object '" + object +
                              "' (known: power_socket, motor_housing, milk_carton)");
}

}  // namespace visatec::silhouette
