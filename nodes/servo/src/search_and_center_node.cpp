// servo.SearchAndCenter: the supervisor's states 1 and 2 over servo::SearchAndCenter.
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "servo_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/servo/search_and_center.hpp"

namespace visatec {

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// The supervisor's options and when the node ends the run.
struct SearchAndCenterNodeOptions : servo::SearchAndCenterOptions {
  std::int64_t max_iterations = 50;
  bool stop_when_centered = true;
};

// A field of the supervisor's options, as a field of the node's.
template <class F>
constexpr F SearchAndCenterNodeOptions::*supervisor(F servo::SearchAndCenterOptions::*member) {
  return member;
}

void describe_search_and_center(OptionsSchema<SearchAndCenterNodeOptions>& s) {
  using O = servo::SearchAndCenterOptions;
  s.field("reference_height", supervisor(&O::reference_height), "height of the reference plane above the base, metres")
      .range(0.01, 5);
  s.field("object_plane_z", supervisor(&O::object_plane_z), "height of the plane the objects lie on, metres");
  s.field("down_rotation", supervisor(&O::down_rotation), "tool rotation vector looking straight down");
  s.field("search_area", supervisor(&O::search_area), "x_min, x_max, y_min, y_max, metres");
  s.field("cells", supervisor(&O::cells), "the search area is cut into cells x cells strata").range(1, 100);
  s.field("seed", supervisor(&O::seed), "random seed of the search").minimum(0);
  s.field("confidence_threshold", supervisor(&O::confidence_threshold),
          "an estimate above it counts as a found object")
      .range(0, 1);
  s.field("tolerance_pixels", supervisor(&O::tolerance_pixels),
          "centred when the object is this close to the principal point")
      .range(0, 1000);
  s.field("gain", supervisor(&O::gain), "fraction of the computed centring move to make").range(0.01, 2);
  s.field("max_iterations", &SearchAndCenterNodeOptions::max_iterations,
          "end the run after this many iterations (0: no limit)")
      .minimum(0);
  s.field("stop_when_centered", &SearchAndCenterNodeOptions::stop_when_centered, "end the run once centred");
  s.field("follow_weak_estimates", supervisor(&O::follow_weak_estimates),
          "in the search, step towards an object seen with low confidence (cut by the border) instead of moving at "
          "random");
  s.rule("search_area", [](const SearchAndCenterNodeOptions& o) -> std::string {
    const auto& a = o.search_area;
    if (!(a[0] < a[1])) return "x_max " + number(a[1]) + " must be above x_min " + number(a[0]);
    if (!(a[2] < a[3])) return "y_max " + number(a[3]) + " must be above y_min " + number(a[2]);
    return "";
  });
  // The camera looks down on the objects: a plane at or above it is never seen.
  s.rule("object_plane_z", [](const SearchAndCenterNodeOptions& o) -> std::string {
    return o.object_plane_z < o.reference_height
               ? ""
               : "must be below reference_height (" + number(o.reference_height) + ")";
  });
}

class SearchAndCenterNode : public Node {
 public:
  static constexpr Input<RobotState> kState{"state", "the robot after its last move"};
  static constexpr Input<ObjectEstimate2D> kEstimate{"estimate", "the object in the image taken there"};
  static constexpr Input<CameraModel> kCamera{"camera", "intrinsics and camera pose wMc of that image"};
  static constexpr Output<RobotCommand> kCommand{"command", "the next move (feed it back to robot.Robot)"};
  static constexpr Output<servo::ServoStatus> kStatus{"status", "iteration, state, tool pose, estimate and image error"};

  static NodeSpec spec() {
    return NodeSpec("servo.SearchAndCenter",
                    "The supervisor's states 1 and 2 (seed 6.1.3): semi-random search in the reference plane until "
                    "an object is found, then centring by moves in that plane. Ends the run when centred.")
        .ports(kState, kEstimate, kCamera, kCommand, kStatus)
        .options<SearchAndCenterNodeOptions>(&describe_search_and_center);
  }

  void open(const OpenContext& c) override {
    const auto& o = c.options<SearchAndCenterNodeOptions>();
    controller_.emplace(o);
    max_iterations_ = o.max_iterations;
    stop_when_centered_ = o.stop_when_centered;
  }

  void process(ProcessContext& c) override {
    servo::ServoDecision d = controller_->step(kState(c), kEstimate(c), kCamera(c));
    const bool converged = d.status.converged;
    kCommand.send(c, d.command);
    kStatus.send(c, std::move(d.status));
    if ((converged && stop_when_centered_) || (max_iterations_ > 0 && c.tick() + 1 >= max_iterations_))
      c.request_stop();
  }

 private:
  std::optional<servo::SearchAndCenter> controller_;
  std::int64_t max_iterations_ = 0;
  bool stop_when_centered_ = true;
};

}  // namespace

void add_search_and_center_node(Registry& registry) { registry.add<SearchAndCenterNode>(); }

}  // namespace visatec
