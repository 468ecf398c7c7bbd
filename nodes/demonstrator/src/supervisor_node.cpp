// demonstrator.Supervisor: the demonstrator's states 1-4 over demonstrator::Supervisor.
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "demonstrator_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/demonstrator/supervisor.hpp"

namespace visatec {

namespace {

constexpr double kDegree = M_PI / 180.0;

struct SupervisorNodeOptions {
  double reference_height = 0.45;
  std::array<double, 3> down_rotation{M_PI, 0.0, 0.0};
  std::array<double, 4> search_area{-0.3, 0.3, -0.3, 0.3};
  int cells = 4;
  std::int64_t seed = 1;
  double confidence_threshold = 0.15;
  std::filesystem::path knowledge;
  std::array<double, 3> optimal_view_deg{0, 0, 0};
  double optimal_distance = 0;
  int iterations_per_state = 0;
  double tolerance_pixels = 1.0;
  double view_tolerance_deg = 1.0;
  double roll_tolerance_deg = 0.1;
  int max_state_iterations = 12;
  double max_view_step_deg = 15;
  double max_rotation_step_deg = 30;
  bool keep_distance = false;
  int lost_limit = 1;
  int survey_views = 0;
  double survey_angle_deg = 10;
  std::vector<double> true_object_pose;
  std::int64_t max_iterations = 60;
  bool stop_when_done = true;

  // The optimal view: the knowledge base's, or optimal_view_deg and
  // optimal_distance where they are given (a distance of 0 keeps the base's).
  demonstrator::SupervisorOptions supervisor() const {
    demonstrator::SupervisorOptions s;
    s.reference_height = reference_height;
    s.down_rotation = down_rotation;
    s.search_area = search_area;
    s.cells = cells;
    s.seed = std::uint64_t(seed);
    s.confidence_threshold = confidence_threshold;
    if (!knowledge.empty()) {
      const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(knowledge);
      const knowledge::ViewLabel& label = base.optimal_view.value().label;
      s.optimal_view = {label.theta, label.phi, label.roll, label.distance};
    } else {
      s.optimal_view = {optimal_view_deg[0] * kDegree, optimal_view_deg[1] * kDegree, optimal_view_deg[2] * kDegree,
                        optimal_distance};
    }
    if (optimal_distance > 0) s.optimal_view.distance = optimal_distance;
    s.iterations_per_state = iterations_per_state;
    s.tolerance_pixels = tolerance_pixels;
    s.view_tolerance = view_tolerance_deg * kDegree;
    s.roll_tolerance = roll_tolerance_deg * kDegree;
    s.max_state_iterations = max_state_iterations;
    s.max_view_step = max_view_step_deg * kDegree;
    s.max_rotation_step = max_rotation_step_deg * kDegree;
    s.keep_distance = keep_distance;
    s.lost_limit = lost_limit;
    s.survey_views = survey_views;
    s.survey_angle = survey_angle_deg * kDegree;
    if (true_object_pose.size() == 6)
      s.true_wMo = Pose::from_array({true_object_pose[0], true_object_pose[1], true_object_pose[2], true_object_pose[3],
                                     true_object_pose[4], true_object_pose[5]});
    return s;
  }

  template <class Schema>
  static void describe(Schema& s) {
    using O = SupervisorNodeOptions;
    s.field("reference_height", &O::reference_height, "height of the reference plane above the base, metres")
        .range(0.01, 5);
    s.field("down_rotation", &O::down_rotation, "tool rotation vector looking straight down");
    s.field("search_area", &O::search_area, "x_min, x_max, y_min, y_max of the search, metres");
    s.field("cells", &O::cells, "the search area is cut into cells x cells strata").range(1, 100);
    s.field("seed", &O::seed, "random seed of the search").minimum(0);
    s.field("confidence_threshold", &O::confidence_threshold, "a fused hypothesis above it is an object found")
        .range(0, 1);
    s.field("knowledge", &O::knowledge,
            "the knowledge base whose optimal view (seed 6.1.2) is the goal; empty: optimal_view_deg")
        .existing_path();
    s.field("optimal_view_deg", &O::optimal_view_deg,
            "theta, phi, roll of the goal view, degrees, when no knowledge base is named");
    s.field("optimal_distance", &O::optimal_distance,
            "distance of the goal view, metres; 0: the knowledge base's")
        .range(0, 10);
    s.field("iterations_per_state", &O::iterations_per_state,
            "moves per state 2-4; 0: until they are small (the seed's experiments: 7)")
        .range(0, 1000);
    s.field("tolerance_pixels", &O::tolerance_pixels, "states 2 and 4: centred within this").range(0, 1000);
    s.field("view_tolerance_deg", &O::view_tolerance_deg, "state 3: at the goal view (direction and roll) within this")
        .range(1e-6, 90);
    s.field("roll_tolerance_deg", &O::roll_tolerance_deg, "state 4: the roll aligned within this").range(1e-6, 90);
    s.field("max_state_iterations", &O::max_state_iterations,
            "without iterations_per_state: a state ends after this many moves even if not converged")
        .range(1, 1000);
    s.field("max_view_step_deg", &O::max_view_step_deg, "state 3: largest step on the half-sphere").range(0.1, 90);
    s.field("max_rotation_step_deg", &O::max_rotation_step_deg,
            "states 3 and 4: largest turn of the camera in one move (keep it under the robot's max_step_rotation)")
        .range(0.1, 180);
    s.field("keep_distance", &O::keep_distance,
            "state 3 on the sphere at the estimated distance (seed); false: at the goal view's distance");
    s.field("lost_limit", &O::lost_limit, "iterations without an object before the search starts again")
        .range(1, 1000);
    s.field("survey_views", &O::survey_views,
            "end of state 3: views on a ring survey_angle_deg around the optimal view, then back onto it, for "
            "estimators fitting over views (silhouette.Pose history_views); 0: none")
        .range(0, 36);
    s.field("survey_angle_deg", &O::survey_angle_deg, "the survey ring's angle from the optimal view")
        .range(0.1, 45);
    s.field("true_object_pose", &O::true_object_pose,
            "wMo of the object in the sim, [x, y, z, rx, ry, rz]: only scores the run (status truth_* errors); empty: "
            "no score");
    s.field("max_iterations", &O::max_iterations, "end the run after this many iterations (0: no limit)").minimum(0);
    s.field("stop_when_done", &O::stop_when_done, "end the run when state 4 is done");
    s.check([](const O& o, OptionsCheck& c) {
      if (!o.true_object_pose.empty() && o.true_object_pose.size() != 6)
        c.error("true_object_pose", "must be empty or six numbers [x, y, z, rx, ry, rz]");
      const auto& a = o.search_area;
      if (!(a[0] < a[1]) || !(a[2] < a[3])) c.error("search_area", "must be x_min < x_max and y_min < y_max");
      if (o.knowledge.empty()) {
        if (!(o.optimal_distance > 0))
          c.error("optimal_distance", "must be positive when no knowledge base names the goal view");
        if (!(o.optimal_view_deg[0] >= 0 && o.optimal_view_deg[0] <= 90))
          c.error("optimal_view_deg", "theta must be within [0, 90] deg (the upper half-sphere)");
        return;
      }
      std::error_code missing;
      if (!std::filesystem::exists(o.knowledge, missing)) return;  // said by existing_path()
      try {
        const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(o.knowledge);
        if (!base.optimal_view)
          c.error("knowledge", "the knowledge base '" + o.knowledge.string() +
                                   "' has no optimal view yet (train it with optimal-view selection, or give "
                                   "optimal_view_deg instead)");
      } catch (const std::exception& e) {
        c.error("knowledge", e.what());
      }
    });
  }
};

class SupervisorNode : public Node {
 public:
  static constexpr Input<RobotState> kState{"state", "the robot after its last move"};
  static constexpr Input<ObjectHypotheses> kHypotheses{"hypotheses", "the fused hypotheses of the image taken there"};
  static constexpr Input<CameraModel> kCamera{"camera", "intrinsics and camera pose wMc (robot and hand-eye) of that image"};
  static constexpr Output<RobotCommand> kCommand{"command", "the next move (feed it back to robot.Robot)"};
  static constexpr Output<demonstrator::SupervisorStatus> kStatus{"status", "iteration, state, poses, best hypothesis, errors"};

  static NodeSpec spec() {
    return NodeSpec("demonstrator.Supervisor",
                    "The demonstrator's supervisor (seed 6.1.3, 6.2.1): search the reference plane, centre the "
                    "object, move on the half-sphere to its optimal view, centre again in the tangent plane.")
        .ports(kState, kHypotheses, kCamera, kCommand, kStatus)
        .options<SupervisorNodeOptions>();
  }

  void open(const OpenContext& c) override {
    const auto& o = c.options<SupervisorNodeOptions>();
    supervisor_.emplace(o.supervisor());
    max_iterations_ = o.max_iterations;
    stop_when_done_ = o.stop_when_done;
  }

  void process(ProcessContext& c) override {
    demonstrator::SupervisorDecision d = supervisor_->step(kState(c), kHypotheses(c), kCamera(c));
    const bool done = d.status.converged;
    kCommand.send(c, d.command);
    kStatus.send(c, std::move(d.status));
    if ((done && stop_when_done_) || (max_iterations_ > 0 && c.tick() + 1 >= max_iterations_)) c.request_stop();
  }

 private:
  std::optional<demonstrator::Supervisor> supervisor_;
  std::int64_t max_iterations_ = 0;
  bool stop_when_done_ = true;
};

}  // namespace

void add_demonstrator_supervisor_node(Registry& registry) { registry.add<SupervisorNode>(); }

}  // namespace visatec
