#pragma once
// The first demonstrator's supervisor (seed 6.1.3 and 6.2.1), states 1 and 2:
//   1. search: bring the camera into the reference plane looking down, then
//      make semi-random moves in that plane until an estimate has confidence
//      above the threshold (a weak estimate, e.g. an object cut by the border,
//      is followed instead of moving at random);
//   2. centre: move in the reference plane until the object is centred to the
//      tolerance; losing the object returns to state 1.
// One call per iteration: the robot state after the last move, the estimate
// from the image taken there, and the camera model of that image.
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/formats/object_estimate_2d.hpp"
#include "visatec/servo/semi_random_search.hpp"

namespace visatec::servo {

enum class ServoState { Search = 1, Center = 2, Done = 3 };

struct ServoStatus {
  std::int64_t iteration = 0;
  ServoState state = ServoState::Search;
  Pose wMt;  // where the image was taken from
  ObjectEstimate2D estimate;
  double image_error = -1;  // pixels from the principal point; -1 without an object
  bool converged = false;
};

struct SearchAndCenterOptions {
  double reference_height = 0.45;  // metres above the base plane (seed 6.1.1)
  double object_plane_z = 0.0;     // where objects lie
  std::array<double, 3> down_rotation{M_PI, 0.0, 0.0};  // tool orientation looking straight down (rotation vector)
  std::array<double, 4> search_area{-0.3, 0.3, -0.3, 0.3};  // x_min, x_max, y_min, y_max, metres, world frame
  int cells = 4;  // the search area is cut into cells x cells strata
  std::uint64_t seed = 1;
  double confidence_threshold = 0.5;
  double tolerance_pixels = 1.0;
  double gain = 1.0;  // fraction of the computed centring move to make
  // Step towards a found but weak estimate instead of moving at random (our
  // addition to the seed's state 1: a half-seen object is a strong hint).
  bool follow_weak_estimates = true;

  SearchArea area() const { return {search_area[0], search_area[1], search_area[2], search_area[3]}; }
};

struct ServoDecision {
  RobotCommand command;
  ServoStatus status;
};

class SearchAndCenter {
 public:
  explicit SearchAndCenter(SearchAndCenterOptions options);
  ServoDecision step(const RobotState& robot, const ObjectEstimate2D& estimate, const CameraModel& camera);
  ServoState state() const { return state_; }

 private:
  RobotCommand search_move(const RobotState& robot);

  SearchAndCenterOptions options_;
  SearchArea area_;
  Eigen::Vector3d down_rotation_;
  SemiRandomSearch search_;
  ServoState state_ = ServoState::Search;
  std::int64_t iteration_ = 0;
};

const char* to_string(ServoState state);

}  // namespace visatec::servo

VISATEC_VALUE_TYPE(visatec::servo::ServoStatus, "servo_status")
