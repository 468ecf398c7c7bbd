// The helper library behind `visatec sim render` (sim_render.hpp).
#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "../sim_render.hpp"
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/sim/render.hpp"
#include "visatec/sim/sim_error.hpp"

namespace visatec::cli {
namespace {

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
}  // namespace visatec::cli

extern "C" __attribute__((visibility("default"))) int visatec_sim_render(const visatec::cli::SimRenderArguments* args) {
  return visatec::cli::run_sim_render(*args);
}
