#pragma once
// What the closed-loop soak checks after each run, as plain functions on the
// files the run left: robotd's executed-motion lines and the servo CSV.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace visatec::soak {

using PoseArray = std::array<double, 6>;

struct Limits {
  std::array<double, 3> workspace_min{-0.4, -0.4, 0.2};
  std::array<double, 3> workspace_max{0.4, 0.4, 0.8};
  double max_step_translation = 0.7;
  double max_step_rotation = 0.35;
};

// `executed SEQ x y z rx ry rz` lines of robotd's stdout, in order.
std::vector<PoseArray> read_executed(const std::filesystem::path& robotd_stdout);

// One message per executed motion that leaves the workspace or steps further
// than the limits from the pose before it (the first from `start`).
std::vector<std::string> check_motions(const PoseArray& start, const std::vector<PoseArray>& motions,
                                       const Limits& limits);

struct CsvCheck {
  int rows = 0;
  std::vector<PoseArray> tools;  // the tool pose of each row
  std::string problem;           // empty: a header and complete rows
};

// servo.Log's CSV: a header and rows of 14 cells (a row cut short is a problem).
CsvCheck check_csv(const std::filesystem::path& csv);

// The angle of the rotation taking rotation vector a to b.
double rotation_between(const PoseArray& a, const PoseArray& b);

}  // namespace visatec::soak
