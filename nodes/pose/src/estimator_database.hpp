#pragma once
// Fields that several pose estimators' databases hold (knowledge/database_file.hpp).
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>

#include "visatec/features/harris.hpp"
#include "visatec/knowledge/database_file.hpp"
#include "visatec/knowledge/view_grid.hpp"

namespace visatec::pose {

inline void write_harris_options(knowledge::DatabaseWriter& w, const features::HarrisOptions& o) {
  for (double x : {o.derivative_sigma, o.integration_sigma, o.k, o.threshold}) w.f64(x);
  for (int x : {o.nms_radius, int(o.subpixel), o.max_keypoints, int(o.window), o.window_size}) w.u32(std::uint32_t(x));
}

// Options read from a database checked against the ranges and rules their
// describe() declares for a graph's parameters (engine/options.hpp), so that a
// corrupt file cannot hand an algorithm what a graph could not: a two_d
// database's nms_radius of 22020 made OpenCV fill a 1.9 GB structuring element
// (knowledge_files fuzz target). Choices are checked where they are read.
template <class Options>
class DatabaseOptionsCheck {
 public:
  DatabaseOptionsCheck(const Options& options, const knowledge::DatabaseReader& reader)
      : options_(options), reader_(reader) {}
  template <class T>
  struct Field {
    const knowledge::DatabaseReader& reader;
    const char* name;
    const T& value;
    Field& range(double low, double high) {
      if (!(double(value) >= low && double(value) <= high))
        reader.fail("holds " + std::string(name) + " " + std::to_string(double(value)) + ", outside " +
                    std::to_string(low) + ".." + std::to_string(high) + " (corrupt)");
      return *this;
    }
    Field& minimum(double low) { return range(low, std::numeric_limits<double>::max()); }
    Field& maximum(double high) { return range(std::numeric_limits<double>::lowest(), high); }
  };
  template <class T>
  Field<T> field(const char* name, T Options::*member, const char*) {
    return {reader_, name, options_.*member};
  }
  template <class T>
  void field(const char*, T Options::*, const char*, std::initializer_list<std::pair<const char*, T>>) {}
  template <class Rule>
  void rule(const char* name, Rule&& rule) {
    const std::string why = rule(options_);
    if (!why.empty()) reader_.fail("holds a " + std::string(name) + " that " + why + " (corrupt)");
  }

 private:
  const Options& options_;
  const knowledge::DatabaseReader& reader_;
};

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
  DatabaseOptionsCheck<features::HarrisOptions> check(o, r);
  features::HarrisOptions::describe(check);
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
