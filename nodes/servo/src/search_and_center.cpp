#include "visatec/servo/search_and_center.hpp"

#include <algorithm>
#include <cmath>

#include "visatec/servo/centering.hpp"

namespace visatec::servo {

const char* to_string(ServoState state) {
  switch (state) {
    case ServoState::Search: return "search";
    case ServoState::Center: return "center";
    case ServoState::Done: return "done";
  }
  return "?";
}

SearchAndCenter::SearchAndCenter(SearchAndCenterOptions options)
    : options_(options),
      area_(options.area()),
      down_rotation_(options.down_rotation[0], options.down_rotation[1], options.down_rotation[2]),
      search_(area_, options.cells, options.cells, options.seed) {}

RobotCommand SearchAndCenter::search_move(const RobotState& robot) {
  (void)robot;
  const Eigen::Vector2d xy = search_.next();
  Pose target;
  target.translation = {xy.x(), xy.y(), options_.reference_height};
  target.rotation = down_rotation_;
  return RobotCommand::move_to(target);
}

ServoDecision SearchAndCenter::step(const RobotState& robot, const ObjectEstimate2D& estimate,
                                    const CameraModel& camera) {
  ServoDecision decision;
  ServoStatus& status = decision.status;
  status.iteration = iteration_++;
  status.wMt = robot.wMt;
  status.estimate = estimate;
  const bool usable = estimate.found && estimate.confidence >= options_.confidence_threshold;
  if (estimate.found)
    status.image_error = std::hypot(estimate.position.x - camera.cx(), estimate.position.y - camera.cy());

  // The camera must look straight down from the reference plane before the
  // image means anything for the search (seed 6.1.3, state 1).
  const bool in_plane = std::abs(robot.wMt.translation.z() - options_.reference_height) < 1e-4 &&
                        Pose::from_array({0, 0, 0, down_rotation_.x(), down_rotation_.y(), down_rotation_.z()})
                                .rotation_matrix()
                                .isApprox(robot.wMt.rotation_matrix(), 1e-6);

  if (state_ == ServoState::Done) {
    status.state = ServoState::Done;
    status.converged = true;
    decision.command = RobotCommand::hold();
    return decision;
  }
  if (!in_plane) {
    Pose target = robot.wMt;
    target.translation.z() = options_.reference_height;
    target.rotation = down_rotation_;
    status.state = state_ = ServoState::Search;
    decision.command = RobotCommand::move_to(target);
    return decision;
  }
  if (!usable) {
    status.state = state_ = ServoState::Search;
    // A weak estimate (an object cut by the image border, say) still says
    // where to look: step towards it, inside the search area, instead of
    // jumping at random. Only nothing at all leads to a random move.
    if (estimate.found && options_.follow_weak_estimates) {
      try {
        const Eigen::Vector3d move = centering_translation(camera, estimate.position, options_.object_plane_z);
        Pose target = robot.wMt;
        target.translation.x() = std::clamp(target.translation.x() + move.x(), area_.x_min, area_.x_max);
        target.translation.y() = std::clamp(target.translation.y() + move.y(), area_.y_min, area_.y_max);
        if ((target.translation - robot.wMt.translation).norm() > 1e-4) {
          decision.command = RobotCommand::move_to(target);
          return decision;
        }
      } catch (const std::invalid_argument&) {
        // no usable geometry: fall back to the random search
      }
    }
    decision.command = search_move(robot);
    return decision;
  }
  state_ = ServoState::Center;
  status.state = ServoState::Center;
  if (status.image_error <= options_.tolerance_pixels) {
    status.converged = true;
    state_ = ServoState::Done;
    decision.command = RobotCommand::hold();
    return decision;
  }
  Eigen::Vector3d move = options_.gain * centering_translation(camera, estimate.position, options_.object_plane_z);
  Pose target = robot.wMt;
  target.translation += Eigen::Vector3d(move.x(), move.y(), 0.0);  // stay in the reference plane
  decision.command = RobotCommand::move_to(target);
  return decision;
}

}  // namespace visatec::servo
