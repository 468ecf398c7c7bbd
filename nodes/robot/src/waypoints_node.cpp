// robot.Waypoints: a fixed list of tool poses, one move a tick, for runs whose
// motion is known in advance (a hand-eye calibration, a repeatability test).
#include <cmath>
#include <string>
#include <vector>

#include "robot_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {
namespace {

struct WaypointsOptions {
  std::vector<double> poses;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("poses", &WaypointsOptions::poses,
            "the tool poses wMt one after another, six numbers each: [x, y, z, rx, ry, rz, x, y, z, ...] "
            "(metres, rotation vectors)")
        .required();
    s.check([](const WaypointsOptions& o, OptionsCheck& c) {
      if (o.poses.empty() || o.poses.size() % 6 != 0) {
        c.error("poses", "needs six numbers a pose, " + std::to_string(o.poses.size()) + " given");
        return;
      }
      for (double v : o.poses)
        if (!std::isfinite(v)) {
          c.error("poses", "must be finite");
          return;
        }
    });
  }
};

class WaypointsNode : public Node {
 public:
  static constexpr Output<RobotCommand> kCommand{"command", "move_to the next pose; the stream ends after the last"};

  static NodeSpec spec() {
    return NodeSpec("robot.Waypoints",
                    "A fixed list of tool poses, one move_to a tick (for robot.Robot's command); the stream ends "
                    "after the last.")
        .ports(kCommand)
        .options<WaypointsOptions>();
  }
  void open(const OpenContext& c) override {
    const auto& p = c.options<WaypointsOptions>().poses;
    for (std::size_t i = 0; i + 6 <= p.size(); i += 6)
      poses_.push_back(Pose::from_array({p[i], p[i + 1], p[i + 2], p[i + 3], p[i + 4], p[i + 5]}));
  }
  void process(ProcessContext& c) override {
    kCommand.send(c, RobotCommand::move_to(poses_[next_]));
    if (++next_ >= poses_.size()) c.end_of_stream();
  }

 private:
  std::vector<Pose> poses_;
  std::size_t next_ = 0;
};

}  // namespace

void add_waypoints_node(Registry& registry) { registry.add<WaypointsNode>(); }

}  // namespace visatec
