// visatec-silhouette-experiments: the seed's silhouette experiment (4.4.5-4.4.6,
// fig. 4.16). The power socket at the world origin, the camera on a half-sphere
// 0.4 m around it: pitch 0-30 deg, yaw 0-360 deg in 5 deg steps. As on the
// seed's robot the camera's pose is known and the object's pose in the world is
// tracked: each frame starts from the previous frame's estimate of wMo (the
// first from the truth turned 10 deg). The camera's pitch and yaw are read back
// from the estimated pose. Then the robustness: background 2 and clutter, a
// start 20 deg and 5 cm away, and the basin of convergence. Writes results.md,
// frames.csv and fig_4_16.png to the output folder; views are cached there.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "visatec/engine/progress_bar.hpp"
#include "visatec/knowledge/view_grid.hpp"
#include "visatec/plot/plot.hpp"
#include "visatec/silhouette/silhouette_pose.hpp"
#include "visatec/sim/render_pool.hpp"

using namespace visatec;
using namespace visatec::silhouette;
namespace fs = std::filesystem;

namespace {

constexpr double kDegree = M_PI / 180.0;

struct Frame {
  double pitch = 0, yaw = 0;  // radians
  Pose wMc;
};

std::string fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

double wrapped(double angle) { return std::remainder(angle, 2.0 * M_PI); }

// The camera's pitch and yaw from the object in the camera (object = world).
std::pair<double, double> pitch_yaw(const Pose& cMo) {
  const Pose oMc = cMo.inverse();
  const Eigen::Vector3d n = oMc.translation.normalized();
  const Eigen::Vector3d down = oMc.rotation_matrix().col(1);  // e_theta (knowledge/view_grid.hpp)
  return {std::acos(std::clamp(n.z(), -1.0, 1.0)), std::atan2(down.y(), down.x())};
}

Pose turned(const Pose& cMo, double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& centre,
            const Eigen::Vector3d& shift) {
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  turn.translation() = centre - turn.linear() * centre;
  Eigen::Isometry3d m = cMo.to_isometry() * turn;
  m.translation() += shift;
  return Pose::from_isometry(m);
}

std::vector<cv::Mat> cached_views(const fs::path& scene, const CameraModel& camera, const std::vector<Frame>& frames,
                                  const sim::RenderOptions& render, const fs::path& cache, const std::string& what) {
  fs::create_directories(cache);
  std::vector<cv::Mat> images(frames.size());
  std::vector<Pose> missing_poses;
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const fs::path file = cache / (std::to_string(i) + ".png");
    if (fs::exists(file)) images[i] = cv::imread(file.string());
    if (images[i].empty()) missing.push_back(i), missing_poses.push_back(frames[i].wMc);
  }
  if (!missing.empty()) {
    ProgressBar bar(what);
    sim::RenderPoolOptions pool;
    pool.render = render;
    pool.progress = [&bar](std::size_t d, std::size_t t) { bar.update(d, t); };
    const auto rendered = sim::render_views(scene, camera, missing_poses, pool);
    for (std::size_t k = 0; k < missing.size(); ++k) {
      images[missing[k]] = rendered[k];
      cv::imwrite((cache / (std::to_string(missing[k]) + ".png")).string(), rendered[k]);
    }
  }
  return images;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The seed's silhouette pose experiment (VISATEC report 4.4.5-4.4.6, fig. 4.16)"};
  fs::path output = "silhouette-experiments";
  fs::path scene = fs::path(VISATEC_SOURCE_DIR) / "sim/scenes/workplace.pov";
  int width = 320, height = 240, antialias = 1;
  double distance = 0.4;
  app.add_option("-o,--output", output, "output folder: results.md, frames.csv, the plot and the cached views");
  app.add_option("--scene", scene, "the workplace scene")->check(CLI::ExistingFile);
  app.add_option("--width", width, "image width, pixels")->check(CLI::Range(32, 4096));
  app.add_option("--height", height, "image height, pixels")->check(CLI::Range(24, 4096));
  app.add_option("--distance", distance, "camera distance, metres")->check(CLI::PositiveNumber);
  app.add_option("--antialias", antialias, "POV-Ray antialias depth")->check(CLI::Range(0, 9));
  CLI11_PARSE(app, argc, argv);

  try {
    const CameraModel camera = CameraModel::from_fov(width, height, 40.0 * kDegree);
    const SurfaceModel model = SurfaceModel::of_object("power_socket", {5, 10, 20, 144});
    const ObjectGeometry& geometry = object_geometry("power_socket");
    const Eigen::Vector3d centre = 0.5 * (geometry.lower() + geometry.upper());
    std::vector<Frame> frames;
    for (int pitch = 0; pitch <= 30; pitch += 5)
      for (int yaw = 0; yaw < 360; yaw += 5)
        frames.push_back({pitch * kDegree, yaw * kDegree,
                          knowledge::half_sphere_view({pitch * kDegree, yaw * kDegree, 0.0, distance})});
    sim::RenderOptions render;
    render.antialias_depth = antialias;
    render.declarations = {{"Object", 1}, {"Background", 1}};
    const std::string size = std::to_string(width) + "x" + std::to_string(height) + "_aa" + std::to_string(antialias);
    const auto images = cached_views(scene, camera, frames, render, output / ("views_" + size), "views");

    // The seed's run: tracking wMo over the frames.
    std::ofstream csv(output / "frames.csv");
    csv << "frame,pitch_deg,yaw_deg,pitch_estimate_deg,yaw_estimate_deg,pitch_error_deg,yaw_error_deg,"
           "rotation_error_deg,translation_error_mm,fit,milliseconds\n";
    Pose wMo = turned(Pose::identity(), 10 * kDegree, Eigen::Vector3d(1, 1, 0), centre, Eigen::Vector3d::Zero());
    double pitch_sum = 0, yaw_sum = 0, ms_sum = 0, rotation_sum = 0;
    std::vector<plot::Series> series(4);
    series[0].title = "pitch, true";
    series[1].title = "pitch, estimated";
    series[2].title = "yaw, true";
    series[3].title = "yaw, estimated";
    std::vector<plot::Series> errors(2);
    errors[0].title = "pitch, absolute error";
    errors[1].title = "yaw, absolute error";
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Pose truth = frames[i].wMc.inverse();
      const auto t0 = std::chrono::steady_clock::now();
      const SilhouettePoseResult r = estimate_pose(images[i], camera, model, frames[i].wMc.inverse() * wMo);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      wMo = frames[i].wMc * r.cMo;
      const auto [pitch, yaw] = pitch_yaw(r.cMo);
      const double pitch_error = std::abs(pitch - frames[i].pitch) / kDegree;
      const double yaw_error = std::abs(wrapped(yaw - frames[i].yaw)) / kDegree;
      pitch_sum += pitch_error, yaw_sum += yaw_error, ms_sum += ms;
      rotation_sum += rotation_distance(r.cMo, truth) / kDegree;
      csv << i << "," << frames[i].pitch / kDegree << "," << frames[i].yaw / kDegree << "," << pitch / kDegree << ","
          << frames[i].yaw / kDegree + wrapped(yaw - frames[i].yaw) / kDegree << "," << pitch_error << "," << yaw_error
          << "," << rotation_distance(r.cMo, truth) / kDegree << "," << translation_distance(r.cMo, truth) * 1000
          << "," << r.fit << "," << ms << "\n";
      const double x = double(i);
      series[0].x.push_back(x), series[0].y.push_back(frames[i].pitch / kDegree);
      series[1].x.push_back(x), series[1].y.push_back(pitch / kDegree);
      series[2].x.push_back(x), series[2].y.push_back(frames[i].yaw / kDegree);
      series[3].x.push_back(x), series[3].y.push_back(frames[i].yaw / kDegree + wrapped(yaw - frames[i].yaw) / kDegree);
      errors[0].x.push_back(x), errors[0].y.push_back(pitch_error);
      errors[1].x.push_back(x), errors[1].y.push_back(yaw_error);
    }
    const double n = double(frames.size());
    std::string md = "| run | frames | mean pitch error (deg) | mean yaw error (deg) | mean rotation error (deg) | ms per frame |\n"
                     "|---|---|---|---|---|---|\n";
    md += "| tracking, black velvet (seed: 1.45 / 1.88) | " + std::to_string(frames.size()) + " | " +
          fixed(pitch_sum / n, 2) + " | " + fixed(yaw_sum / n, 2) + " | " + fixed(rotation_sum / n, 2) + " | " +
          fixed(ms_sum / n, 1) + " |\n";
    std::cout << md;
    plot::LinePlotOptions po;
    po.x_label = "frame (pitch outer, yaw inner)";
    po.y_label = "degrees";
    po.title = "Fig. 4.16: true and estimated camera angles";
    try {
      plot::write_line_plot(output / "fig_4_16.png", series, po);
      po.title = "Fig. 4.16: absolute errors";
      plot::write_line_plot(output / "fig_4_16_errors.png", errors, po);
    } catch (const std::exception& e) {
      std::cerr << "no plot: " << e.what() << "\n";
    }

    // Robustness: starts from the truth turned about random axes (fixed seed).
    std::mt19937 rng(4);
    std::normal_distribution<double> normal;
    const auto random_axis = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized(); };
    const auto converged = [](const SilhouettePoseResult& r, const Pose& truth) {
      return rotation_distance(r.cMo, truth) < 2.0 * kDegree && translation_distance(r.cMo, truth) < 0.005;
    };
    md += "\n| start | frames | converged (< 2 deg, < 5 mm) | mean rotation error of the converged (deg) |\n|---|---|---|---|\n";
    for (double start_deg : {5.0, 10.0, 20.0, 30.0}) {
      int ok = 0, total = 0;
      double sum = 0;
      for (std::size_t i = 0; i < frames.size(); i += 12) {
        const Pose truth = frames[i].wMc.inverse();
        for (int k = 0; k < 2; ++k) {
          const SilhouettePoseResult r =
              estimate_pose(images[i], camera, model, turned(truth, start_deg * kDegree, random_axis(), centre, {0, 0, 0}));
          ++total;
          if (converged(r, truth)) ++ok, sum += rotation_distance(r.cMo, truth) / kDegree;
        }
      }
      const std::string row = "| " + fixed(start_deg, 0) + " deg | " + std::to_string(total) + " | " +
                              fixed(100.0 * ok / total, 0) + " % | " + fixed(ok ? sum / ok : 0.0, 2) + " |\n";
      md += row;
      std::cout << row << std::flush;
    }
    // 5 cm is some 60 pixels at 0.4 m: the outline is searched that far too.
    for (const auto& [radius, align] : {std::pair{40.0, false}, std::pair{100.0, false}, std::pair{40.0, true}}) {
      int ok = 0, total = 0;
      double sum = 0;
      SilhouettePoseOptions options;
      options.search_radius = radius;
      options.align_centroid = align;
      for (std::size_t i = 0; i < frames.size(); i += 12) {
        const Pose truth = frames[i].wMc.inverse();
        const Eigen::Vector3d shift = 0.05 * random_axis();
        const SilhouettePoseResult r = estimate_pose(
            images[i], camera, model, turned(truth, 20 * kDegree, random_axis(), centre, shift), options);
        ++total;
        if (converged(r, truth)) ++ok, sum += rotation_distance(r.cMo, truth) / kDegree;
      }
      md += "| 20 deg and 5 cm, search radius " + fixed(radius, 0) + " px" + (align ? ", centroids aligned" : "") +
            " | " + std::to_string(total) + " | " +
            fixed(100.0 * ok / total, 0) + " % | " + fixed(ok ? sum / ok : 0.0, 2) + " |\n";
    }
    md += "\n| scene (pitch 30 deg, yaw every 30 deg, start 10 deg away) | frames | converged | mean rotation error (deg) |\n|---|---|---|---|\n";
    for (const auto& [name, background, clutter, channel] :
         {std::tuple{"background 2 (conveyor belt)", 2, 0, OutlineChannel::brightness},
          std::tuple{"background 2, outline by chroma", 2, 0, OutlineChannel::chroma},
          std::tuple{"black velvet, clutter 2 (occluder)", 1, 2, OutlineChannel::brightness},
          std::tuple{"black velvet, clutter 2, outline by chroma", 1, 2, OutlineChannel::chroma},
          std::tuple{"background 2, clutter 2", 2, 2, OutlineChannel::brightness},
          std::tuple{"background 2, clutter 2, outline by chroma", 2, 2, OutlineChannel::chroma}}) {
      std::vector<Frame> subset;
      for (int yaw = 0; yaw < 360; yaw += 30)
        subset.push_back({30 * kDegree, yaw * kDegree, knowledge::half_sphere_view({30 * kDegree, yaw * kDegree, 0.0, distance})});
      sim::RenderOptions r2 = render;
      r2.declarations = {{"Object", 1}, {"Background", double(background)}, {"Clutter", double(clutter)}};
      const auto views = cached_views(scene, camera, subset, r2,
                                      output / ("views_" + size + "_b" + std::to_string(background) + "_c" +
                                                std::to_string(clutter)),
                                      name);
      int ok = 0;
      double sum = 0;
      SilhouettePoseOptions options;
      options.channel = channel;
      std::mt19937 same_starts(7);  // each scene from the same starts
      std::normal_distribution<double> n01;
      for (std::size_t i = 0; i < subset.size(); ++i) {
        const Pose truth = subset[i].wMc.inverse();
        const Eigen::Vector3d axis(n01(same_starts), n01(same_starts), n01(same_starts));
        const SilhouettePoseResult r =
            estimate_pose(views[i], camera, model, turned(truth, 10 * kDegree, axis, centre, {0, 0, 0}), options);
        ok += converged(r, truth);
        sum += rotation_distance(r.cMo, truth) / kDegree;
      }
      md += std::string("| ") + name + " | " + std::to_string(subset.size()) + " | " +
            fixed(100.0 * ok / subset.size(), 0) + " % | " + fixed(sum / subset.size(), 2) + " |\n";
    }
    std::ofstream(output / "results.md") << md;
    std::cout << md;
  } catch (const std::exception& e) {
    std::cerr << "visatec-silhouette-experiments: " << e.what() << "\n";
    return 1;
  }
}
