#pragma once
#include <filesystem>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/sim/render_options.hpp"

namespace visatec {

// camera.Sim: the virtual camera on the robot's hand.
class SimCameraNode : public Node {
 public:
  static NodeSpec spec();
  void open(const OpenContext& context) override;
  void process(ProcessContext& context) override;

 private:
  std::filesystem::path scene_;
  Pose tMc_;
  CameraModel camera_;
  sim::RenderOptions options_;
  bool grayscale_ = false;
};

// Parses "Name=1, Other=2.5" into declarations; throws ParamError naming the item.
std::map<std::string, double> parse_declarations(const std::string& text);

}  // namespace visatec
