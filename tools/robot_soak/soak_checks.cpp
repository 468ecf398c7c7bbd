#include "soak_checks.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <fstream>
#include <sstream>

namespace visatec::soak {

namespace {

Eigen::Matrix3d rotation(const PoseArray& p) {
  const Eigen::Vector3d r(p[3], p[4], p[5]);
  const double angle = r.norm();
  if (angle == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

std::string pose_text(const PoseArray& p) {
  std::ostringstream s;
  s << "[" << p[0] << ", " << p[1] << ", " << p[2] << ", " << p[3] << ", " << p[4] << ", " << p[5] << "]";
  return s.str();
}

}  // namespace

double rotation_between(const PoseArray& a, const PoseArray& b) {
  return Eigen::AngleAxisd(rotation(a).transpose() * rotation(b)).angle();
}

std::vector<PoseArray> read_executed(const std::filesystem::path& robotd_stdout) {
  std::ifstream in(robotd_stdout);
  std::vector<PoseArray> motions;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("executed ", 0) != 0) continue;
    std::istringstream s(line.substr(9));
    long long sequence = 0;
    PoseArray p{};
    if (s >> sequence >> p[0] >> p[1] >> p[2] >> p[3] >> p[4] >> p[5]) motions.push_back(p);
  }
  return motions;
}

std::vector<std::string> check_motions(const PoseArray& start, const std::vector<PoseArray>& motions,
                                       const Limits& limits) {
  constexpr double kSlack = 1e-9;  // the controller's own bounds are inclusive
  std::vector<std::string> problems;
  PoseArray previous = start;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const PoseArray& p = motions[i];
    const std::string where = "executed motion " + std::to_string(i + 1) + " to " + pose_text(p);
    for (int k = 0; k < 3; ++k)
      if (!(p[k] >= limits.workspace_min[k] - kSlack && p[k] <= limits.workspace_max[k] + kSlack))
        problems.push_back(where + ": outside the workspace");
    const double step = std::hypot(p[0] - previous[0], p[1] - previous[1], p[2] - previous[2]);
    if (!(step <= limits.max_step_translation + kSlack))
      problems.push_back(where + ": a step of " + std::to_string(step) + " m");
    const double turn = rotation_between(previous, p);
    if (!(turn <= limits.max_step_rotation + kSlack))
      problems.push_back(where + ": a turn of " + std::to_string(turn) + " rad");
    previous = p;
  }
  return problems;
}

CsvCheck check_csv(const std::filesystem::path& csv) {
  CsvCheck result;
  std::ifstream in(csv);
  if (!in) {
    result.problem = csv.string() + " is missing";
    return result;
  }
  std::string line;
  if (!std::getline(in, line) || line.rfind("iteration,", 0) != 0) {
    result.problem = csv.string() + " has no header";
    return result;
  }
  for (int number = 2; std::getline(in, line); ++number) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (cells.size() != 14) {
      result.problem = csv.string() + ":" + std::to_string(number) + ": " + std::to_string(cells.size()) +
                       " cells, expected 14";
      return result;
    }
    PoseArray tool{};
    for (int k = 0; k < 6; ++k) tool[std::size_t(k)] = std::stod(cells[std::size_t(2 + k)]);
    result.tools.push_back(tool);
    ++result.rows;
  }
  return result;
}

}  // namespace visatec::soak
