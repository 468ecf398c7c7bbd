#pragma once
// `visatec sim render` runs in a helper library (lib/visatec/visatec_sim_render.so)
// that the program loads only for this command: the POV-Ray camera and image
// writing pull in OpenCV's imgcodecs and its dependency tree, which no other
// command needs.
#include <string>
#include <vector>

namespace visatec::cli {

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

// The helper's entry point: the exit status (0 ok, 1 render failed, 2 usage or
// configuration error).
using SimRenderEntry = int (*)(const SimRenderArguments*);
inline constexpr const char* kSimRenderLibrary = "visatec_sim_render.so";
inline constexpr const char* kSimRenderEntry = "visatec_sim_render";

}  // namespace visatec::cli
