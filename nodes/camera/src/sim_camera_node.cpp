#include "sim_camera_node.hpp"

#include <cmath>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "visatec/sim/render.hpp"

namespace visatec {

std::map<std::string, double> parse_declarations(const std::string& text) {
  std::map<std::string, double> result;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto first = item.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    item = item.substr(first, item.find_last_not_of(" \t") + 1 - first);
    const auto equals = item.find('=');
    std::size_t used = 0;
    double value = 0;
    if (equals != std::string::npos) {
      try {
        value = std::stod(item.substr(equals + 1), &used);
      } catch (const std::exception&) {
        used = 0;
      }
    }
    if (equals == std::string::npos || used == 0 || used != item.size() - equals - 1)
      throw ParamError("declarations: '" + item + "' is not NAME=NUMBER");
    std::string name = item.substr(0, equals);
    name.erase(name.find_last_not_of(" \t") + 1);
    result[name] = value;
  }
  return result;
}

NodeSpec SimCameraNode::spec() {
  return NodeSpec("camera.Sim",
                  "The POV-Ray virtual camera on the robot's hand (seed 5.4, 6.3.2): renders `scene` from "
                  "wMc = state.wMt * tMc with pin-hole intrinsics (camera_file, or width/height/fov_deg).")
      .input<RobotState>("state", "the robot state; its wMt is the tool in the world")
      .output<cv::Mat>("image", "the rendered view, 8-bit BGR (or grey)")
      .output<CameraModel>("camera", "the intrinsics with wMc of this view")
      .required_param("scene", ParamType::String, "POV-Ray scene file (no camera, no lights A/B)")
      .param("tMc", std::vector<double>{0, 0, 0, 0, 0, 0}, "hand-eye: the camera in the tool [x,y,z,rx,ry,rz]")
      .param("camera_file", "", "OpenCV calibration YAML; empty: width, height and fov_deg")
      .param("width", 640, "image width, pixels (without camera_file)").range(1, 20000)
      .param("height", 480, "image height, pixels (without camera_file)").range(1, 20000)
      .param("fov_deg", 60.0, "horizontal field of view, degrees (without camera_file)").range(0.01, 179)
      .param("light_a", true, "light A on")
      .param("light_b", true, "light B on")
      .param("antialias", 3, "antialiasing depth, 0: one ray a pixel").range(0, 9)
      .param("declarations", "", "scene declarations \"Name=1, Other=2.5\" (e.g. Background=2, Object=1)")
      .param("grayscale", false, "output a single-channel grey image (seed 6.3.2)")
      .param("povray", "povray", "the povray program")
      .concurrent();  // each render runs in its own process and folder
}

void SimCameraNode::open(const OpenContext& context) {
  const auto& p = context.params();
  scene_ = context.resolve_path(p.get_string("scene"));
  if (!std::filesystem::is_regular_file(scene_))
    throw ParamError(context.node_id() + ": scene file " + scene_.string() + " does not exist");
  const auto& t = p.get_float_list("tMc");
  if (t.size() != 6) throw ParamError(context.node_id() + ": tMc must be 6 numbers [x, y, z, rx, ry, rz]");
  tMc_ = Pose::from_array({t[0], t[1], t[2], t[3], t[4], t[5]});
  if (!p.get_string("camera_file").empty())
    camera_ = CameraModel::read(context.resolve_path(p.get_string("camera_file")));
  else
    camera_ = CameraModel::from_fov(int(p.get_int("width")), int(p.get_int("height")),
                                    p.get_float("fov_deg") * M_PI / 180.0);
  options_.light_a.on = p.get_bool("light_a");
  options_.light_b.on = p.get_bool("light_b");
  options_.antialias_depth = int(p.get_int("antialias"));
  options_.povray = p.get_string("povray");
  options_.declarations = parse_declarations(p.get_string("declarations"));
  grayscale_ = p.get_bool("grayscale");
}

void SimCameraNode::process(ProcessContext& context) {
  const auto& state = context.input<RobotState>("state");
  CameraModel camera = camera_;
  camera.wMc = state.wMt * tMc_;
  cv::Mat image = sim::render(scene_, camera, *camera.wMc, options_);
  if (grayscale_) cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  context.output("image", std::move(image));
  context.output("camera", std::move(camera));
}

}  // namespace visatec
