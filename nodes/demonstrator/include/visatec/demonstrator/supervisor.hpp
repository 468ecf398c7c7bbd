#pragma once
// The demonstrator's supervisor (seed 6.1.3, 6.2.1), states 1 to 4, driven by
// fused 6-DOF hypotheses (fusion.MultiCue):
//   1. search: the camera looks straight down from the reference plane and
//      makes semi-random moves in it until a hypothesis has a confidence above
//      the threshold;
//   2. centre: moves in the reference plane until the object's reference point
//      is on the optical axis;
//   3. half-sphere: moves in steps on the sphere around the estimated object,
//      at its estimated distance, towards the optimal view of the knowledge
//      base (its viewing direction and roll), always looking at the object;
//   4. tangent plane: centres again by moves in the camera's own x-y plane
//      (tangent to the sphere at the optimal view) and turns about the optical
//      axis to align the roll with the optimal view's;
//   then done. A run that loses the object for `lost_limit` iterations in
//   states 2-4 goes back to state 1, except on the survey's ring (laid out at
//   its start, so its views need no estimate).
// Each state ends when its moves are small (operation; at most
// `max_state_iterations` moves, as estimates jitter), or after a fixed
// number of iterations (`iterations_per_state`, the seed's experiments, 6.2.4:
// 7 each); in state 3 the fixed count splits the way into equal steps.
// The camera pose comes from the robot and the hand-eye transform (the camera
// model's wMc); the tool target is wMc_target * inverse(tMc), tMc taken from
// the robot state and that camera pose.
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/servo/semi_random_search.hpp"

namespace visatec::demonstrator {

// Survey belongs to state 3: looks at the object from around the optimal view
// before the last move onto it (SupervisorOptions::survey_views).
enum class SupervisorState { Search = 1, Center = 2, HalfSphere = 3, TangentPlane = 4, Done = 5, Survey = 6 };
const char* to_string(SupervisorState state);

// The optimal view (seed 6.1.2) in the object's frame: the viewing direction
// (theta, phi), the camera's roll and the distance, as the knowledge base's
// view labels (knowledge/view_grid.hpp).
struct TargetView {
  double theta = 0.0;     // radians
  double phi = 0.0;       // radians
  double roll = 0.0;      // radians
  double distance = 0.4;  // metres
};

struct SupervisorOptions {
  double reference_height = 0.45;                        // metres above the base (seed 6.1.1)
  std::array<double, 3> down_rotation{M_PI, 0.0, 0.0};   // tool rotation vector looking straight down
  std::array<double, 4> search_area{-0.3, 0.3, -0.3, 0.3};  // x_min, x_max, y_min, y_max, metres
  int cells = 4;                                          // strata of the semi-random search
  std::uint64_t seed = 1;
  double confidence_threshold = 0.15;  // a fused hypothesis above it is an object found
  TargetView optimal_view;
  int iterations_per_state = 0;       // 0: until the moves are small; 7: the seed's experiments
  double tolerance_pixels = 1.0;      // states 2 and 4: centred
  double view_tolerance = 1.0 * M_PI / 180.0;   // state 3: at the optimal view (direction and roll)
  double roll_tolerance = 0.1 * M_PI / 180.0;   // state 4: roll aligned
  int max_state_iterations = 12;  // operation: a state that has not converged after this many moves ends
  double max_view_step = 15.0 * M_PI / 180.0;   // state 3: largest step on the sphere (operation)
  double max_rotation_step = 30.0 * M_PI / 180.0;  // states 3 and 4: largest turn of the camera a move
  // State 3 on the sphere of the estimated distance (the seed's reading) or of
  // the optimal view's distance (default: it ends at the training pose).
  bool keep_distance = false;
  int lost_limit = 1;                 // iterations without an object before state 1 again
  // At the end of state 3, views on a ring `survey_angle` around the optimal
  // view, then back to the ring's centre and from there onto the optimal view
  // as the estimate at the centre has it: the object seen from several directions, for
  // estimators that fit over views (silhouette.Pose history_views). Each view
  // constrains the tilt across its line of sight weakly; the ring's views
  // constrain one another's. 0: none (the seed's state 3).
  int survey_views = 0;
  double survey_angle = 10.0 * M_PI / 180.0;
  // The object's true pose, only to score the run (SupervisorStatus::truth_*);
  // it never steers.
  std::optional<Pose> true_wMo;

  servo::SearchArea area() const { return {search_area[0], search_area[1], search_area[2], search_area[3]}; }
};

// Why the options cannot run ("" when they can); `which` receives the field.
std::string check_supervisor_options(const SupervisorOptions& options, std::string* which = nullptr);

struct SupervisorStatus {
  std::int64_t iteration = 0;
  SupervisorState state = SupervisorState::Search;  // the state this iteration's move belongs to
  Pose wMt;                     // where the image was taken from
  Pose wMc;                     // the camera there (robot and hand-eye)
  bool found = false;           // a hypothesis above the threshold
  ObjectHypothesis best;        // the best hypothesis, when found
  Pose wMo;                     // its object pose in the world, when found
  double image_error = -1;      // pixels from the principal point; -1 without an object
  double view_error = -1;       // radians from the optimal view's direction (estimated)
  double roll_error = -1;       // radians from the optimal view's roll (estimated)
  bool converged = false;       // done
  // Against the optimal view of the true object (the seed's 6.4 measures), when
  // SupervisorOptions::true_wMo is given; -1 otherwise.
  double truth_position_error = -1;  // metres, camera to its goal pose
  double truth_angular_error = -1;   // radians, camera to its goal pose
  double truth_roll_error = -1;      // radians, about the optical axis
  double estimate_angular_error = -1;  // radians, estimated wMo to the true one (when found)
  double estimate_position_error = -1; // metres
  bool command_rejected = false;     // the robot refused the last move (its message in the log)
};

struct SupervisorDecision {
  RobotCommand command;
  SupervisorStatus status;
};

class Supervisor {
 public:
  // Throws std::invalid_argument for options check_supervisor_options refuses.
  explicit Supervisor(SupervisorOptions options);
  // One iteration: the robot after its last move, the fused hypotheses of the
  // image taken there and that image's camera (with wMc).
  SupervisorDecision step(const RobotState& robot, const ObjectHypotheses& hypotheses, const CameraModel& camera);
  SupervisorState state() const { return state_; }
  // The rotation about the optical axis (z) in the swing-twist decomposition
  // of `rotation`, radians in (-pi, pi].
  static double twist_about_z(const Eigen::Matrix3d& rotation);
  // The camera pose of the optimal view for an object at wMo, at `distance`.
  Pose optimal_camera_pose(const Pose& wMo, double distance) const;

 private:
  void enter(SupervisorState state);
  RobotCommand tool_move(const Pose& wMc_target, const RobotState& robot, const CameraModel& camera) const;

  SupervisorOptions options_;
  servo::SemiRandomSearch search_;
  SupervisorState state_ = SupervisorState::Search;
  std::int64_t iteration_ = 0;
  int in_state_ = 0;  // iterations made in the current state
  int lost_ = 0;
  int surveyed_ = 0;     // survey moves made
  Pose survey_wMo_;      // the estimate and its optimal view when the survey began
  Pose survey_target_;
};

}  // namespace visatec::demonstrator

VISATEC_VALUE_TYPE(visatec::demonstrator::SupervisorStatus, "supervisor_status")
