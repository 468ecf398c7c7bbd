#include "visatec/sim/render.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "visatec/engine/process.hpp"
#include "visatec/sim/ppm_image.hpp"
#include "povray_batch.hpp"
#include "povray_invocation.hpp"
#include "visatec/sim/scene_coordinates.hpp"
#include "visatec/sim/sim_error.hpp"
#include "visatec/sim/temporary_directory.hpp"

namespace visatec::sim {
namespace {

std::string number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string vector_sdl(const Eigen::Vector3d& v) {
  // Appended, not "<" + string: GCC 12 reports a false -Wrestrict on that.
  std::string sdl = "<";
  sdl += number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + ">";
  return sdl;
}

std::string light_sdl(const char* name, const Light& light) {
  std::ostringstream out;
  out << "#declare " << name << " = " << (light.on ? 1 : 0) << ";\n";
  out << "#if (" << name << ")\n  light_source { " << vector_sdl(world_to_scene(light.position)) << " color rgb "
      << number(light.intensity) << " }\n#end\n";
  return out.str();
}

}  // namespace

std::string view_include(const CameraModel& camera, const std::vector<Pose>& wMc, const RenderOptions& options) {
  if (wMc.empty()) throw SimError("render: no camera poses");
  std::ostringstream out;
  out << "// Written by visatec::sim for this render: camera, lights, world transform.\n";
  out << "// World (right-handed, z up) to scene (POV-Ray, left-handed, y up): swap y and z.\n";
  out << "#declare VisatecWorld = transform { matrix <1, 0, 0,  0, 0, 1,  0, 1, 0,  0, 0, 0> };\n";
  out << "global_settings { assumed_gamma 1.0 }\n";
  static const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
  for (const auto& [name, value] : options.declarations) {
    if (!std::regex_match(name, identifier)) throw SimError("render: declaration name '" + name + "' is not an SDL identifier");
    out << "#declare " << name << " = " << number(value) << ";\n";
  }
  out << light_sdl("VisatecLightA", options.light_a) << light_sdl("VisatecLightB", options.light_b);

  const std::size_t n = wMc.size();
  std::vector<PovCamera> cameras;
  for (const auto& pose : wMc) cameras.push_back(pov_camera(camera, pose));
  auto table = [&](const char* name, auto member) {
    out << "#declare " << name << " = array[" << n << "] {\n";
    for (std::size_t i = 0; i < n; ++i) out << "  " << vector_sdl(cameras[i].*member) << (i + 1 < n ? ",\n" : "\n");
    out << "};\n";
  };
  out << "#declare VisatecViewCount = " << n << ";\n";
  table("VisatecLocations", &PovCamera::location);
  table("VisatecDirections", &PovCamera::direction);
  table("VisatecRights", &PovCamera::right);
  table("VisatecUps", &PovCamera::up);
  // A batch runs as animation frames 1..n; a single view is frame 0.
  out << "#declare VisatecView = min(max(frame_number, 1), VisatecViewCount) - 1;\n";
  out << "camera {\n  perspective\n  location VisatecLocations[VisatecView]\n"
         "  direction VisatecDirections[VisatecView]\n  right VisatecRights[VisatecView]\n"
         "  up VisatecUps[VisatecView]\n}\n";
  return out.str();
}

namespace {

bool has_distortion(const CameraModel& camera) {
  return std::any_of(camera.distortion.begin(), camera.distortion.end(), [](double d) { return d != 0.0; });
}

// Undistorted pixel positions (in `target`'s pixel frame) of distorted pixels.
std::vector<cv::Point2f> undistorted_positions(const std::vector<cv::Point2f>& distorted, const CameraModel& camera,
                                               const CameraModel& target) {
  std::vector<cv::Point2f> undistorted;
  cv::undistortPoints(distorted, undistorted, cv::Mat(camera.camera_matrix), camera.distortion, cv::noArray(),
                      cv::Mat(target.camera_matrix));
  return undistorted;
}

std::vector<cv::Point2f> pixel_grid(int width, int height) {
  std::vector<cv::Point2f> pixels;
  pixels.reserve(std::size_t(width) * height);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) pixels.emplace_back(float(u), float(v));
  return pixels;
}

}  // namespace

CameraModel ideal_camera_for(const CameraModel& camera) {
  if (!has_distortion(camera)) return camera;
  std::vector<cv::Point2f> rim;
  for (int u = 0; u < camera.width; ++u) {
    rim.emplace_back(float(u), 0.0f);
    rim.emplace_back(float(u), float(camera.height - 1));
  }
  for (int v = 0; v < camera.height; ++v) {
    rim.emplace_back(0.0f, float(v));
    rim.emplace_back(float(camera.width - 1), float(v));
  }
  const auto ideal_rim = undistorted_positions(rim, camera, camera);
  double u_min = 0, u_max = camera.width - 1, v_min = 0, v_max = camera.height - 1;
  for (const auto& p : ideal_rim) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    u_min = std::min(u_min, double(p.x));
    u_max = std::max(u_max, double(p.x));
    v_min = std::min(v_min, double(p.y));
    v_max = std::max(v_max, double(p.y));
  }
  // Two pixels of margin for bilinear sampling; at most 3x the size each way.
  const double left = std::min(std::ceil(-u_min) + 2, double(camera.width));
  const double top = std::min(std::ceil(-v_min) + 2, double(camera.height));
  const double right = std::min(std::ceil(u_max - (camera.width - 1)) + 2, double(camera.width));
  const double bottom = std::min(std::ceil(v_max - (camera.height - 1)) + 2, double(camera.height));
  CameraModel ideal = camera;
  ideal.distortion.clear();
  ideal.width = camera.width + int(left + right);
  ideal.height = camera.height + int(top + bottom);
  ideal.camera_matrix(0, 2) += left;
  ideal.camera_matrix(1, 2) += top;
  return ideal;
}

namespace detail {

std::vector<cv::Mat> render_batch(const std::filesystem::path& scene, const CameraModel& camera,
                                  const std::vector<Pose>& wMc, const RenderOptions& options, BatchControl& control) {
  check_render_request(camera, options);
  if (has_distortion(camera)) {
    const CameraModel ideal = ideal_camera_for(camera);
    auto images = render_batch(scene, ideal, wMc, options, control);
    for (auto& image : images) image = apply_distortion(image, ideal, camera);
    return images;
  }
  if (wMc.empty()) return {};
  const auto scene_file = checked_scene(scene);

  TemporaryDirectory folder;
  if (options.keep_temporary_files) {
    folder.keep();
    spdlog::info("sim: render folder {} is kept", folder.path().string());
  }
  const auto& dir = folder.path();
  write_povray_config(dir, scene_file);
  write_text(dir / "view.inc", view_include(camera, wMc, options));
  write_text(dir / "main.pov", "#version 3.7;\n#include \"view.inc\"\n#include \"" + sdl_path(scene_file) + "\"\n");
  std::filesystem::create_directories(dir / "frames");

  std::vector<std::string> argv =
      povray_arguments(dir / "main.pov", dir / "frames" / "view.ppm", scene_file, camera, options);
  if (wMc.size() > 1) {
    argv.push_back("+KFI1");
    argv.push_back("+KFF" + std::to_string(wMc.size()));
    argv.push_back("+KI1");
    argv.push_back("+KF" + std::to_string(wMc.size()));
  }
  spdlog::debug("sim: {} views of {} in {}", wMc.size(), scene_file.string(), dir.string());

  const auto written_frames = [&] {
    std::vector<std::filesystem::path> frames;
    std::error_code ignored;
    for (const auto& entry : std::filesystem::directory_iterator(dir / "frames", ignored))
      if (entry.path().extension() == ".ppm") frames.push_back(entry.path());
    return frames;
  };
  ProcessResult result;
  try {
    // HOME: the povray.conf written above.
    result = run_process({.argv = argv,
                          .working_directory = dir,
                          .environment = {{"HOME", dir.string()}},
                          .timeout = options.timeout,
                          .merge_stderr = true,
                          .check_exit_status = false,
                          .cancel = control.cancel});
  } catch (const ProcessError& e) {
    control.frames_written = written_frames().size();
    throw SimError(e.what());
  }
  if (options.keep_temporary_files) write_text(dir / "povray.log", result.output);
  if (result.exit_code != 0) {
    control.frames_written = written_frames().size();
    throw SimError("povray (" + options.povray.string() + ") failed on " + scene_file.string() + " with exit status " +
                   std::to_string(result.exit_code) + ":\n" + output_tail(result.output));
  }

  std::vector<std::filesystem::path> frames = written_frames();
  control.frames_written = frames.size();
  // POV-Ray pads frame numbers to a common width, so name order is frame order.
  std::sort(frames.begin(), frames.end());
  if (frames.size() != wMc.size())
    throw SimError("povray (" + options.povray.string() + ") wrote " + std::to_string(frames.size()) + " images for " +
                   std::to_string(wMc.size()) + " views of " + scene_file.string() + ":\n" + output_tail(result.output));
  std::vector<cv::Mat> images;
  for (const auto& frame : frames) {
    cv::Mat image = read_ppm(frame);
    if (image.type() != CV_8UC3 || image.cols != camera.width || image.rows != camera.height)
      throw SimError("povray wrote an unreadable or wrongly sized image " + frame.filename().string() + " for " +
                     scene_file.string());
    images.push_back(image);
  }
  return images;
}

}  // namespace detail

std::vector<cv::Mat> render_batch(const std::filesystem::path& scene, const CameraModel& camera,
                                  const std::vector<Pose>& wMc, const RenderOptions& options) {
  detail::BatchControl control;
  return detail::render_batch(scene, camera, wMc, options, control);
}

cv::Mat render(const std::filesystem::path& scene, const CameraModel& camera, const Pose& wMc,
               const RenderOptions& options) {
  return render_batch(scene, camera, {wMc}, options).front();
}

cv::Mat apply_distortion(const cv::Mat& ideal, const CameraModel& ideal_camera, const CameraModel& camera) {
  if (!has_distortion(camera) && ideal_camera.camera_matrix == camera.camera_matrix && ideal.cols == camera.width &&
      ideal.rows == camera.height)
    return ideal.clone();
  const auto positions = undistorted_positions(pixel_grid(camera.width, camera.height), camera, ideal_camera);
  const cv::Mat map(camera.height, camera.width, CV_32FC2, const_cast<cv::Point2f*>(positions.data()));
  cv::Mat result;
  cv::remap(ideal, result, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return result;
}

cv::Mat apply_distortion(const cv::Mat& ideal, const CameraModel& camera) {
  CameraModel ideal_camera = camera;
  ideal_camera.distortion.clear();
  ideal_camera.width = ideal.cols;
  ideal_camera.height = ideal.rows;
  return apply_distortion(ideal, ideal_camera, camera);
}

}  // namespace visatec::sim
