#pragma once
// robot.Robot: executes one RobotCommand per tick and outputs the RobotState.
#include <memory>

#include "visatec/engine/node.hpp"
#include "visatec/robot/robot.hpp"

namespace visatec {

class RobotNode : public Node {
 public:
  static NodeSpec spec();
  void open(const OpenContext& context) override;
  void process(ProcessContext& context) override;
  void close() override;

 private:
  std::unique_ptr<robot::Robot> robot_;
  bool fail_on_reject_ = false;
};

}  // namespace visatec
