#include "visatec/robot/safety_limits.hpp"

#include <cmath>
#include <cstdio>

namespace visatec::robot {

namespace {
template <class... Args>
std::string format(const char* pattern, Args... args) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, pattern, args...);
  return buffer;
}
const char* const kAxis[] = {"x", "y", "z"};
}  // namespace

std::string SafetyLimits::check_position(const Pose& pose) const {
  if (!pose.translation.allFinite() || !pose.rotation.allFinite()) return "the pose has a non-finite number";
  for (int i = 0; i < 3; ++i) {
    const double v = pose.translation[i];
    if (v < workspace_min[i] || v > workspace_max[i])
      return format("tool %s = %.9g m is outside the workspace [%.9g, %.9g] m", kAxis[i], v, workspace_min[i],
                    workspace_max[i]);
  }
  return {};
}

std::string SafetyLimits::check_motion(const Pose& from, const Pose& to) const {
  std::string why = check_position(to);
  if (!why.empty()) return why;
  const double step = translation_distance(from, to);
  // Written as !(a <= b) so a NaN step is rejected too.
  if (!(step <= max_step_translation))
    return format("translation step %.9g m exceeds the maximum step %.9g m", step, max_step_translation);
  const double turn = rotation_distance(from, to);
  if (!(turn <= max_step_rotation))
    return format("rotation step %.9g rad exceeds the maximum step %.9g rad", turn, max_step_rotation);
  return {};
}

std::string SafetyLimits::check_self() const {
  if (!workspace_min.allFinite() || !workspace_max.allFinite()) return "the workspace box has a non-finite bound";
  for (int i = 0; i < 3; ++i)
    if (workspace_min[i] > workspace_max[i])
      return format("workspace min %s = %.9g is above max %.9g", kAxis[i], workspace_min[i], workspace_max[i]);
  if (!(max_step_translation > 0) || !std::isfinite(max_step_translation))
    return format("max step translation %.9g m must be positive and finite", max_step_translation);
  if (!(max_step_rotation > 0) || !std::isfinite(max_step_rotation))
    return format("max step rotation %.9g rad must be positive and finite", max_step_rotation);
  return {};
}

}  // namespace visatec::robot
