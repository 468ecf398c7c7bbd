#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/sim/render.hpp"
#include "visatec/sim/sim_error.hpp"

namespace visatec::cli {
namespace {

struct SimRenderArguments {
  std::string scene;
  std::string pose;
  std::string camera_file;
  int width = 640;
  int height = 480;
  double fov_degrees = 60.0;
  std::string output;
  bool light_a = true;
  bool light_b = true;
  int antialias = 3;
  std::string povray = "povray";
  std::vector<std::string> defines;
};

// "x,y,z,rx,ry,rz" -> Pose; throws std::invalid_argument with the reason.
Pose parse_pose(const std::string& text) {
  std::array<double, 6> values{};
  std::stringstream in(text);
  std::string item;
  std::size_t count = 0;
  while (std::getline(in, item, ',')) {
    if (count == 6) throw std::invalid_argument("--pose needs exactly 6 numbers x,y,z,rx,ry,rz");
    std::size_t used = 0;
    try {
      values[count] = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used == 0 || used != item.size() || !std::isfinite(values[count]))
      throw std::invalid_argument("--pose: '" + item + "' is not a number");
    ++count;
  }
  if (count != 6) throw std::invalid_argument("--pose needs exactly 6 numbers x,y,z,rx,ry,rz, got " + std::to_string(count));
  return Pose::from_array(values);
}

int run_sim_render(const SimRenderArguments& args) {
  Pose wMc;
  CameraModel camera;
  sim::RenderOptions options;
  try {
    wMc = parse_pose(args.pose);
    if (!args.camera_file.empty()) {
      camera = CameraModel::read(args.camera_file);
    } else {
      if (args.width <= 0 || args.height <= 0) throw std::invalid_argument("--width and --height must be positive");
      if (!(args.fov_degrees > 0 && args.fov_degrees < 180)) throw std::invalid_argument("--fov must be in (0, 180) degrees");
      camera = CameraModel::from_fov(args.width, args.height, args.fov_degrees * M_PI / 180.0);
    }
    for (const auto& define : args.defines) {
      const auto equals = define.find('=');
      if (equals == std::string::npos) throw std::invalid_argument("--define '" + define + "' is not NAME=VALUE");
      std::size_t used = 0;
      const std::string value = define.substr(equals + 1);
      double number = 0;
      try {
        number = std::stod(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != value.size()) throw std::invalid_argument("--define " + define + ": value is not a number");
      options.declarations[define.substr(0, equals)] = number;
    }
  } catch (const std::exception& e) {
    std::cerr << "visatec sim render: " << e.what() << "\n";
    return 2;
  }
  if (!std::filesystem::is_regular_file(args.scene)) {
    std::cerr << "visatec sim render: scene file " << args.scene << " does not exist\n";
    return 2;
  }
  options.light_a.on = args.light_a;
  options.light_b.on = args.light_b;
  options.antialias_depth = args.antialias;
  options.povray = args.povray;
  try {
    const cv::Mat image = sim::render(args.scene, camera, wMc, options);
    if (!cv::imwrite(args.output, image)) {
      std::cerr << "visatec sim render: cannot write " << args.output << "\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "visatec sim render: " << e.what() << "\n";
    return 1;
  }
  spdlog::info("sim render: wrote {} ({}x{})", args.output, camera.width, camera.height);
  return 0;
}

}  // namespace

void add_sim_commands(CLI::App& app, CommandResult& result) {
  auto* sim = app.add_subcommand("sim", "The POV-Ray virtual camera");
  sim->require_subcommand(1);
  auto args = std::make_shared<SimRenderArguments>();
  auto* render = sim->add_subcommand(
      "render",
      "Render one view of a POV-Ray scene with the virtual camera.\n"
      "The pose is the CAMERA in the WORLD (wMc), [x,y,z,rx,ry,rz]: metres and a rotation vector in radians; "
      "world z up, camera frame as OpenCV (x right, y down, z forward). Exit status: 0 ok, 1 render failed, "
      "2 usage or configuration error.");
  render->add_option("--scene", args->scene, "POV-Ray scene file (no camera, no lights A/B)")->required();
  render->add_option("--pose", args->pose, "camera in world wMc: x,y,z,rx,ry,rz (m, rad)")->required();
  auto* camera = render->add_option("--camera", args->camera_file, "OpenCV calibration YAML (intrinsics, distortion)");
  auto* width = render->add_option("--width", args->width, "image width in pixels (without --camera)")->capture_default_str();
  auto* height = render->add_option("--height", args->height, "image height in pixels (without --camera)")->capture_default_str();
  auto* fov = render->add_option("--fov", args->fov_degrees, "horizontal field of view in DEGREES (without --camera)")->capture_default_str();
  camera->excludes(width)->excludes(height)->excludes(fov);
  render->add_option("-o,--output", args->output, "output image (.png)")->required();
  render->add_option("--light-a", args->light_a, "light A on (true/false)")->capture_default_str();
  render->add_option("--light-b", args->light_b, "light B on (true/false)")->capture_default_str();
  render->add_option("--antialias", args->antialias, "antialiasing depth 0..9 (0: one ray a pixel)")->capture_default_str()
      ->check(CLI::Range(0, 9));
  render->add_option("--povray", args->povray, "povray program")->capture_default_str();
  render->add_option("--define", args->defines, "scene declaration NAME=VALUE (repeatable)");
  render->callback([args, &result] { result.exit_code = run_sim_render(*args); });
}

}  // namespace visatec::cli
