#pragma once
// Fields that several pose estimators' databases hold (knowledge/database_file.hpp).
#include <cstdint>

#include "visatec/features/harris.hpp"
#include "visatec/knowledge/database_file.hpp"
#include "visatec/knowledge/view_grid.hpp"

namespace visatec::pose {

inline void write_harris_options(knowledge::DatabaseWriter& w, const features::HarrisOptions& o) {
  for (double x : {o.derivative_sigma, o.integration_sigma, o.k, o.threshold}) w.f64(x);
  for (int x : {o.nms_radius, int(o.subpixel), o.max_keypoints, int(o.window), o.window_size}) w.u32(std::uint32_t(x));
}

inline features::HarrisOptions read_harris_options(knowledge::DatabaseReader& r) {
  features::HarrisOptions o;
  o.derivative_sigma = r.f64();
  o.integration_sigma = r.f64();
  o.k = r.f64();
  o.threshold = r.f64();
  o.nms_radius = int(r.u32());
  o.subpixel = r.u32() != 0;
  o.max_keypoints = int(r.u32());
  const std::uint32_t window = r.u32();
  if (window > std::uint32_t(features::HarrisWindow::Box)) r.fail("holds an unknown Harris window (corrupt)");
  o.window = features::HarrisWindow(window);
  o.window_size = int(r.u32());
  return o;
}

inline void write_view_label(knowledge::DatabaseWriter& w, const knowledge::ViewLabel& l) {
  for (double x : {l.theta, l.phi, l.roll, l.distance}) w.f64(x);
}

inline knowledge::ViewLabel read_view_label(knowledge::DatabaseReader& r) {
  knowledge::ViewLabel l;
  l.theta = r.f64();
  l.phi = r.f64();
  l.roll = r.f64();
  l.distance = r.f64();
  return l;
}

}  // namespace visatec::pose
