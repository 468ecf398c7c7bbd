#pragma once
// What every POV-Ray run of the sim shares: the checked scene path, the
// povray.conf that permits the scene's folder and the render folder, and the
// command line (size, PPM output, linear gamma, no jitter, antialiasing).
#include <filesystem>
#include <string>
#include <vector>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/sim/render_options.hpp"

namespace visatec::sim::detail {

// POV-Ray strings treat backslash as an escape and end at a quote: throws SimError for those.
std::string sdl_path(const std::filesystem::path& path);

void write_text(const std::filesystem::path& file, const std::string& text);

// The scene as an absolute path; SimError when it is not a file.
std::filesystem::path checked_scene(const std::filesystem::path& scene);

// Checks the image size and antialiasing depth (SimError).
void check_render_request(const CameraModel& camera, const RenderOptions& options);

// Writes `folder`/.povray/3.7/povray.conf; povray must run with HOME=folder.
void write_povray_config(const std::filesystem::path& folder, const std::filesystem::path& scene_file);

// povray's arguments for rendering `input` into `output` (frame numbers are
// appended in animation mode); without animation options.
std::vector<std::string> povray_arguments(const std::filesystem::path& input, const std::filesystem::path& output,
                                          const std::filesystem::path& scene_file, const CameraModel& camera,
                                          const RenderOptions& options);

}  // namespace visatec::sim::detail
