#include "visatec/demonstrator/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "visatec/knowledge/view_grid.hpp"

namespace visatec::demonstrator {

namespace {

bool finite_positive(double value) { return std::isfinite(value) && value > 0.0; }

// The shortest rotation taking direction a onto direction b.
Eigen::Matrix3d rotation_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

double Supervisor::twist_about_z(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  return std::remainder(2.0 * std::atan2(q.z(), q.w()), 2.0 * M_PI);
}

const char* to_string(SupervisorState state) {
  switch (state) {
    case SupervisorState::Search: return "search";
    case SupervisorState::Center: return "center";
    case SupervisorState::HalfSphere: return "half_sphere";
    case SupervisorState::TangentPlane: return "tangent_plane";
    case SupervisorState::Done: return "done";
    case SupervisorState::Survey: return "survey";
  }
  return "?";
}

std::string check_supervisor_options(const SupervisorOptions& o, std::string* which) {
  auto fail = [which](const char* field, std::string why) {
    if (which) *which = field;
    return why;
  };
  if (!finite_positive(o.reference_height)) return fail("reference_height", "must be positive");
  const auto& a = o.search_area;
  if (!(a[0] < a[1]) || !(a[2] < a[3])) return fail("search_area", "must be x_min < x_max, y_min < y_max");
  if (o.cells < 1) return fail("cells", "must be at least 1");
  if (!(o.confidence_threshold >= 0 && o.confidence_threshold <= 1)) return fail("confidence_threshold", "must be within [0, 1]");
  if (!(o.optimal_view.theta >= 0 && o.optimal_view.theta <= M_PI / 2))
    return fail("optimal_view", "theta must be within [0, 90] deg (the upper half-sphere)");
  if (!finite_positive(o.optimal_view.distance)) return fail("optimal_view", "distance must be positive");
  if (o.iterations_per_state < 0) return fail("iterations_per_state", "must be 0 (until converged) or more");
  if (!(o.tolerance_pixels >= 0)) return fail("tolerance_pixels", "must not be negative");
  if (!finite_positive(o.view_tolerance)) return fail("view_tolerance", "must be positive");
  if (!finite_positive(o.roll_tolerance)) return fail("roll_tolerance", "must be positive");
  if (o.max_state_iterations < 1) return fail("max_state_iterations", "must be at least 1");
  if (!finite_positive(o.max_view_step)) return fail("max_view_step", "must be positive");
  if (!finite_positive(o.max_rotation_step)) return fail("max_rotation_step", "must be positive");
  if (o.lost_limit < 1) return fail("lost_limit", "must be at least 1");
  if (o.survey_views < 0 || o.survey_views > 36) return fail("survey_views", "must be within [0, 36]");
  if (!finite_positive(o.survey_angle) || o.survey_angle > M_PI / 4)
    return fail("survey_angle", "must be positive and at most 45 deg");
  return "";
}

Supervisor::Supervisor(SupervisorOptions options)
    : options_(options), search_(options.area(), options.cells, options.cells, options.seed) {
  if (std::string which, why = check_supervisor_options(options_, &which); !why.empty())
    throw std::invalid_argument("supervisor: " + which + " " + why);
}

void Supervisor::enter(SupervisorState state) {
  state_ = state;
  in_state_ = 0;
  lost_ = 0;
}

Pose Supervisor::optimal_camera_pose(const Pose& wMo, double distance) const {
  knowledge::ViewLabel label;
  label.theta = options_.optimal_view.theta;
  label.phi = options_.optimal_view.phi;
  label.roll = options_.optimal_view.roll;
  label.distance = distance;
  return wMo * knowledge::half_sphere_view(label);
}

RobotCommand Supervisor::tool_move(const Pose& wMc_target, const RobotState& robot, const CameraModel& camera) const {
  const Pose tMc = robot.wMt.inverse() * *camera.wMc;
  return RobotCommand::move_to(wMc_target * tMc.inverse());
}

SupervisorDecision Supervisor::step(const RobotState& robot, const ObjectHypotheses& hypotheses,
                                    const CameraModel& camera) {
  if (!camera.wMc) throw std::invalid_argument("supervisor: the camera model has no pose wMc");
  SupervisorDecision decision;
  SupervisorStatus& status = decision.status;
  status.iteration = iteration_++;
  status.wMt = robot.wMt;
  status.wMc = *camera.wMc;
  status.command_rejected = robot.last_command_rejected;
  const Pose& wMc = status.wMc;

  const ObjectHypothesis* best = nullptr;
  for (const auto& h : hypotheses.ranked)
    if (h.confidence >= options_.confidence_threshold && h.cMo.translation.z() > 0.0 &&
        (!best || h.confidence > best->confidence))
      best = &h;
  status.found = best != nullptr;
  Pose target_wMc;  // the optimal view of the estimated object
  if (best) {
    status.best = *best;
    status.wMo = wMc * best->cMo;
    const Eigen::Vector3d& p = best->cMo.translation;
    status.image_error = std::hypot(camera.fx() * p.x() / p.z(), camera.fy() * p.y() / p.z());
    const double distance =
        options_.keep_distance ? (wMc.translation - status.wMo.translation).norm() : options_.optimal_view.distance;
    target_wMc = optimal_camera_pose(status.wMo, distance);
    const Pose oMc = status.wMo.inverse() * wMc, oMc_target = status.wMo.inverse() * target_wMc;
    status.view_error = angle_between(oMc.translation, oMc_target.translation);
    status.roll_error = std::abs(twist_about_z(wMc.rotation_matrix().transpose() * target_wMc.rotation_matrix()));
  }

  if (options_.true_wMo) {
    const Pose goal = optimal_camera_pose(*options_.true_wMo, options_.optimal_view.distance);
    status.truth_position_error = translation_distance(wMc, goal);
    status.truth_angular_error = rotation_distance(wMc, goal);
    status.truth_roll_error = std::abs(twist_about_z(wMc.rotation_matrix().transpose() * goal.rotation_matrix()));
    if (best) {
      status.estimate_angular_error = rotation_distance(status.wMo, *options_.true_wMo);
      status.estimate_position_error = translation_distance(status.wMo, *options_.true_wMo);
    }
  }

  const Eigen::Vector3d down(options_.down_rotation[0], options_.down_rotation[1], options_.down_rotation[2]);
  const Pose down_pose = Pose::from_array({0, 0, 0, down.x(), down.y(), down.z()});
  const int fixed = options_.iterations_per_state;

  if (state_ == SupervisorState::Done) {
    status.state = SupervisorState::Done;
    status.converged = true;
    decision.command = RobotCommand::hold();
    return decision;
  }

  // States 2-4 without an object: back to the search once it stays lost.
  // Not on the survey's ring once it is laid out: its views need no estimate,
  // and a ring view beyond the training views may find nothing while the
  // optimal view, where the survey returns, still does.
  const bool on_ring = state_ == SupervisorState::Survey && surveyed_ > 0;
  if (state_ != SupervisorState::Search && !best && !on_ring) {
    if (++lost_ < options_.lost_limit) {
      status.state = state_;
      decision.command = RobotCommand::hold();
      return decision;
    }
    enter(SupervisorState::Search);
  }

  if (state_ == SupervisorState::Search) {
    status.state = SupervisorState::Search;
    const bool in_plane = std::abs(robot.wMt.translation.z() - options_.reference_height) < 1e-4 &&
                          down_pose.rotation_matrix().isApprox(robot.wMt.rotation_matrix(), 1e-6);
    if (!in_plane) {
      // Into the plane, turning towards looking down by at most
      // max_rotation_step a move, so that the robot's step limit never
      // refuses the way from a start turned far from it.
      const Eigen::Quaterniond now(robot.wMt.rotation_matrix()), goal(down_pose.rotation_matrix());
      const double turn = now.angularDistance(goal);
      const double fraction = turn > options_.max_rotation_step ? options_.max_rotation_step / turn : 1.0;
      Eigen::Isometry3d target = robot.wMt.to_isometry();
      target.linear() = now.slerp(fraction, goal).toRotationMatrix();
      target.translation().z() = options_.reference_height;
      decision.command = RobotCommand::move_to(fraction < 1.0 ? Pose::from_isometry(target)
                                                              : Pose{target.translation(), down});
      return decision;
    }
    if (!best) {
      const Eigen::Vector2d xy = search_.next();
      Pose target;
      target.translation = {xy.x(), xy.y(), options_.reference_height};
      target.rotation = down;
      decision.command = RobotCommand::move_to(target);
      return decision;
    }
    enter(SupervisorState::Center);
  }

  if (state_ == SupervisorState::Center) {
    const bool centred = status.image_error <= options_.tolerance_pixels;
    if ((fixed > 0 && in_state_ >= fixed) || (fixed == 0 && (centred || in_state_ >= options_.max_state_iterations))) {
      enter(SupervisorState::HalfSphere);
    } else {
      status.state = SupervisorState::Center;
      ++in_state_;
      // Put the optical axis through the object's reference point, moving in
      // the reference plane (the world's x-y plane at reference height).
      const Eigen::Vector3d axis = wMc.rotation_matrix().col(2);
      const Eigen::Vector3d to_object = status.wMo.translation - wMc.translation;
      Eigen::Vector3d move = to_object - to_object.dot(axis) * axis;
      move.z() = 0.0;
      Pose target = wMc;
      target.translation += move;
      decision.command = tool_move(target, robot, camera);
      return decision;
    }
  }

  if (state_ == SupervisorState::HalfSphere) {
    const bool arrived = status.view_error <= options_.view_tolerance && status.roll_error <= options_.view_tolerance;
    if ((fixed > 0 && in_state_ >= fixed) || (fixed == 0 && (arrived || in_state_ >= options_.max_state_iterations))) {
      enter(options_.survey_views > 0 ? SupervisorState::Survey : SupervisorState::TangentPlane);
    } else {
      status.state = SupervisorState::HalfSphere;
      // A step along the great circle from the current viewing direction to the
      // optimal one, at the estimated distance, looking at the object; the
      // camera's orientation turns by the same fraction.
      const Pose oMc = status.wMo.inverse() * wMc, oMc_target = status.wMo.inverse() * target_wMc;
      const double turn = rotation_distance(oMc, oMc_target);
      const double fraction =
          fixed > 0 ? 1.0 / double(fixed - in_state_)
                    : std::min({1.0, options_.max_view_step / std::max(status.view_error, 1e-12),
                                options_.max_rotation_step / std::max(turn, 1e-12)});
      ++in_state_;
      const double distance = oMc_target.translation.norm();
      const Eigen::Vector3d n_now = oMc.translation.normalized(), n_target = oMc_target.translation.normalized();
      const Eigen::Vector3d n_step =
          (Eigen::Quaterniond::Identity().slerp(fraction, Eigen::Quaterniond::FromTwoVectors(n_now, n_target)) * n_now)
              .normalized();
      const Eigen::Quaterniond r_now(oMc.rotation_matrix()), r_target(oMc_target.rotation_matrix());
      Eigen::Matrix3d r_step = r_now.slerp(fraction, r_target).toRotationMatrix();
      r_step = rotation_between(r_step.col(2), -n_step) * r_step;  // look at the reference point
      Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
      step.linear() = r_step;
      step.translation() = distance * n_step;
      decision.command = tool_move(status.wMo * Pose::from_isometry(step), robot, camera);
      return decision;
    }
  }

  if (state_ == SupervisorState::Survey) {
    status.state = SupervisorState::Survey;
    ++in_state_;
    // The ring is laid out once, around the optimal view of the estimate at
    // the survey's start: an estimate from a ring view (further from the
    // training views) does not move the ring.
    if (surveyed_ == 0) {
      survey_wMo_ = status.wMo;
      survey_target_ = target_wMc;
    }
    if (surveyed_ < options_.survey_views) {
      // The optimal view turned about the object's reference point, about an
      // axis across its line of sight: still looking at the object.
      const double around = 2.0 * M_PI * double(surveyed_) / double(options_.survey_views);
      const Eigen::Matrix3d r = survey_target_.rotation_matrix();
      const Eigen::Vector3d axis = std::cos(around) * r.col(0) + std::sin(around) * r.col(1);
      Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
      turn.linear() = Eigen::AngleAxisd(options_.survey_angle, axis).toRotationMatrix();
      turn.translation() = survey_wMo_.translation - turn.linear() * survey_wMo_.translation;
      ++surveyed_;
      decision.command = tool_move(Pose::from_isometry(turn * survey_target_.to_isometry()), robot, camera);
      return decision;
    }
    // Back to the ring's centre first, a pose that needs no estimate: there
    // the estimate starts from the optimal view, where the estimators are at
    // their best (seed 6.1.2), and fits the whole ring's views with it (from
    // the last ring view it would start from that view's hypotheses).
    if (surveyed_ == options_.survey_views) {
      ++surveyed_;
      decision.command = tool_move(survey_target_, robot, camera);
      return decision;
    }
    // Onto the optimal view as that estimate has it; state 4 follows. An
    // estimate that has moved further than the ring's angle from the one the
    // survey began with is taken for a lost one, as is no estimate, and the
    // survey's own centre is the goal.
    surveyed_ = 0;
    enter(SupervisorState::TangentPlane);
    const bool trusted = best && rotation_distance(status.wMo, survey_wMo_) <= options_.survey_angle &&
                         translation_distance(status.wMo, survey_wMo_) <=
                             options_.survey_angle * (survey_target_.translation - survey_wMo_.translation).norm();
    decision.command = tool_move(trusted ? target_wMc : survey_target_, robot, camera);
    return decision;
  }

  if (state_ == SupervisorState::TangentPlane) {
    const bool done = status.image_error <= options_.tolerance_pixels && status.roll_error <= options_.roll_tolerance;
    if ((fixed > 0 && in_state_ >= fixed) || (fixed == 0 && (done || in_state_ >= options_.max_state_iterations))) {
      enter(SupervisorState::Done);
      status.state = SupervisorState::Done;
      status.converged = true;
      decision.command = RobotCommand::hold();
      return decision;
    }
    status.state = SupervisorState::TangentPlane;
    ++in_state_;
    // Move in the camera's own x-y plane to put the reference point on the
    // optical axis, and turn about that axis onto the optimal view's roll.
    const Eigen::Vector3d& p = best->cMo.translation;
    const double full_roll = twist_about_z(wMc.rotation_matrix().transpose() * target_wMc.rotation_matrix());
    const double roll = std::clamp(full_roll, -options_.max_rotation_step, options_.max_rotation_step);
    Eigen::Isometry3d move = Eigen::Isometry3d::Identity();
    move.linear() = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    move.translation() = Eigen::Vector3d(p.x(), p.y(), 0.0);
    decision.command = tool_move(wMc * Pose::from_isometry(move), robot, camera);
    return decision;
  }
  status.state = state_;
  decision.command = RobotCommand::hold();
  return decision;
}

}  // namespace visatec::demonstrator
