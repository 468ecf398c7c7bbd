#include "povray_invocation.hpp"

#include <cstdio>
#include <fstream>

#include "visatec/sim/sim_error.hpp"

namespace visatec::sim::detail {

std::string sdl_path(const std::filesystem::path& path) {
  const std::string text = path.string();
  if (text.find_first_of("\"\\\n") != std::string::npos)
    throw SimError("path " + text + ": quotes, backslashes and newlines are not allowed in a POV-Ray path");
  return text;
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  if (!out) throw SimError("cannot write " + file.string());
}

std::filesystem::path checked_scene(const std::filesystem::path& scene) {
  std::error_code error;
  const auto scene_file = std::filesystem::absolute(scene, error);
  if (error || !std::filesystem::is_regular_file(scene_file))
    throw SimError("render: scene file " + scene.string() + " does not exist");
  return scene_file;
}

void check_render_request(const CameraModel& camera, const RenderOptions& options) {
  if (camera.width <= 0 || camera.height <= 0 || camera.width > 20000 || camera.height > 20000)
    throw SimError("render: image size " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                   " is out of range");
  if (options.antialias_depth < 0 || options.antialias_depth > 9)
    throw SimError("render: antialias_depth must be 0..9");
}

void write_povray_config(const std::filesystem::path& folder, const std::filesystem::path& scene_file) {
  // POV-Ray's file I/O security reads a user povray.conf under $HOME: permit
  // the scene's folder (its includes and image maps) and the render folder.
  std::filesystem::create_directories(folder / ".povray/3.7");
  write_text(folder / ".povray/3.7/povray.conf",
             "[File I/O Security]\nrestricted\n[Shellout Security]\nforbidden\n[Permitted Paths]\nread* = " +
                 sdl_path(scene_file.parent_path()) + "\nread+write* = " + sdl_path(folder) + "\n");
}

std::vector<std::string> povray_arguments(const std::filesystem::path& input, const std::filesystem::path& output,
                                          const std::filesystem::path& scene_file, const CameraModel& camera,
                                          const RenderOptions& options) {
  std::vector<std::string> argv = {options.povray.string(),
                                   "+I" + input.string(),
                                   "+O" + output.string(),
                                   "+W" + std::to_string(camera.width),
                                   "+H" + std::to_string(camera.height),
                                   "+FP8",  // PPM: read without OpenCV imgcodecs (ppm_image.hpp)
                                   "File_Gamma=1.0",  // linear output: pixel value proportional to light
                                   "-D",
                                   "-P",
                                   "-J",  // no jitter: identical renders
                                   "+L" + sdl_path(scene_file.parent_path())};
  if (options.antialias_depth > 0) {
    char threshold[32];  // povray rejects "+A0": always give a decimal point
    std::snprintf(threshold, sizeof threshold, "+A%.6f", options.antialias_threshold);
    argv.push_back(threshold);
    argv.push_back("+AM1");
    argv.push_back("+R" + std::to_string(options.antialias_depth));
  } else {
    argv.push_back("-A");
  }
  if (options.threads > 0) argv.push_back("+WT" + std::to_string(options.threads));
  return argv;
}

}  // namespace visatec::sim::detail
