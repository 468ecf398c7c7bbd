// visatec sim render: the options here, the rendering in the helper library
// (sim_render.hpp).
#include <dlfcn.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "registry_setup.hpp"
#include "sim_render.hpp"

namespace visatec::cli {
namespace {

int run_sim_render(const SimRenderArguments& args) {
  const auto library = helper_library(kSimRenderLibrary);
  if (library.empty()) {
    std::cerr << "visatec sim render: the helper library " << kSimRenderLibrary << " is not installed\n";
    return 1;
  }
  void* handle = ::dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    std::cerr << "visatec sim render: cannot load " << library.string() << ": " << ::dlerror() << "\n";
    return 1;
  }
  auto entry = reinterpret_cast<SimRenderEntry>(::dlsym(handle, kSimRenderEntry));
  if (!entry) {
    std::cerr << "visatec sim render: " << library.string() << " exports no " << kSimRenderEntry << "\n";
    return 1;
  }
  return entry(&args);  // the library stays loaded until the program ends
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
