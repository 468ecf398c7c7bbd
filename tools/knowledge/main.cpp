// visatec-knowledge-experiments: the seed's pose test of 4.2.3 (fig. 4.9) for
// the reference estimator. Trains the power socket on theta 0-40, phi 0-180 in
// 10 deg steps and estimates the "worst case" views half-way between them
// (theta 5, 15, 25, 35; phi 5, 15, ..., 175): theta and phi mean absolute
// errors, the rate within 10 deg, and the seed's 6.4 errors of cMo. Writes
// results.md and a plot to the output folder; views are cached there.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/nearest_view_estimator.hpp"
#include "visatec/engine/progress_bar.hpp"
#include "visatec/knowledge/render_views.hpp"
#include "visatec/knowledge/training.hpp"
#include "visatec/plot/plot.hpp"
#include "visatec/pose/pose_errors.hpp"

using namespace visatec;
using namespace visatec::knowledge;
namespace fs = std::filesystem;

namespace {

constexpr double kDegree = M_PI / 180.0;

struct Configuration {
  std::string name;
  NearestViewOptions options;
};

struct Row {
  std::string name;
  double theta_mae = 0, phi_mae = 0, within = 0, angular_median = 0, position_median = 0, roll_median = 0;
  double milliseconds = 0;
  std::vector<double> theta, phi;  // estimates, degrees
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The reference estimator on the seed's half-way views (VISATEC report 4.2.3, fig. 4.9)"};
  fs::path output = "knowledge-experiments";
  fs::path scene = fs::path(VISATEC_SOURCE_DIR) / "sim/scenes/workplace.pov";
  std::string povray = "povray";
  int width = 320, height = 240, antialias = 0;
  double fov_deg = 40, distance = 0.4;
  app.add_option("-o,--output", output, "output folder: results.md, the plot, the knowledge base and the test views");
  app.add_option("--scene", scene, "the workplace scene")->check(CLI::ExistingFile);
  app.add_option("--povray", povray, "the povray program");
  app.add_option("--width", width, "image width, pixels")->check(CLI::Range(32, 4096));
  app.add_option("--height", height, "image height, pixels")->check(CLI::Range(24, 4096));
  app.add_option("--fov", fov_deg, "horizontal field of view, degrees")->check(CLI::Range(1.0, 170.0));
  app.add_option("--distance", distance, "camera distance from the reference point, metres")->check(CLI::PositiveNumber);
  app.add_option("--antialias", antialias, "POV-Ray antialias depth (0: one ray a pixel)")->check(CLI::Range(0, 9));
  CLI11_PARSE(app, argc, argv);

  try {
    TrainingSettings s;
    s.knowledge = output / "power_socket";
    s.object = "power_socket";
    s.scene = scene;
    s.camera = CameraModel::from_fov(width, height, fov_deg * kDegree);
    s.grid.distance = distance;
    s.render.povray = povray;
    s.render.antialias_depth = antialias;
    {
      ProgressBar bar("training views");
      s.progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
      train_object(s);
    }
    const KnowledgeBase base = read_knowledge_base(s.knowledge);

    // The test views: cached PNGs, rendered once.
    std::vector<ViewLabel> tests;
    for (double theta = 5; theta < 40; theta += 10)
      for (double phi = 5; phi < 180; phi += 10) tests.push_back({theta * kDegree, phi * kDegree, 0, distance});
    const fs::path cache = output / ("test_views_" + std::to_string(width) + "x" + std::to_string(height) + "_aa" +
                                     std::to_string(antialias));
    fs::create_directories(cache);
    std::vector<cv::Mat> images(tests.size());
    std::vector<Pose> missing_poses;
    std::vector<std::size_t> missing;
    for (std::size_t i = 0; i < tests.size(); ++i) {
      images[i] = cv::imread((cache / (std::to_string(i) + ".png")).string());
      if (images[i].empty()) missing.push_back(i), missing_poses.push_back(base.wMo * half_sphere_view(tests[i]));
    }
    if (!missing.empty()) {
      ProgressBar bar("test views");
      sim::RenderOptions render = s.render;
      render.declarations = base.render.declarations;
      const auto rendered = render_training_views(base.render.scene, base.camera, missing_poses, render,
                                                  [&bar](std::size_t d, std::size_t t) { bar.update(d, t); });
      for (std::size_t k = 0; k < missing.size(); ++k) {
        images[missing[k]] = rendered[k];
        cv::imwrite((cache / (std::to_string(missing[k]) + ".png")).string(), rendered[k]);
      }
    }

    std::vector<Configuration> configurations(3);
    configurations[0].name = "nearest view, rotation search, refined between neighbours (default)";
    configurations[1].name = "nearest view, rotation search, not refined";
    configurations[1].options.interpolate = false;
    configurations[2].name = "nearest view, no rotation search (alpha = 0), refined";
    configurations[2].options.rotation_steps = 1;
    std::vector<Row> rows;
    for (const Configuration& c : configurations) {
      auto estimator = load_estimator(s.knowledge, NearestViewEstimator::kName);
      auto& nearest = dynamic_cast<NearestViewEstimator&>(*estimator);
      NearestViewOptions options = c.options;
      options.template_size = nearest.options().template_size;
      nearest.set_options(options);
      Row row;
      row.name = c.name;
      std::vector<double> angular, position, roll;
      std::size_t within = 0;
      const auto start = std::chrono::steady_clock::now();
      for (std::size_t i = 0; i < tests.size(); ++i) {
        const ObjectHypotheses h = nearest.estimate(images[i], base.camera, 5);
        const Pose truth = (base.wMo * half_sphere_view(tests[i])).inverse() * base.wMo;
        if (h.empty()) {
          row.theta.push_back(NAN), row.phi.push_back(NAN);
          row.theta_mae += 90, row.phi_mae += 180;
          continue;
        }
        const ObjectHypothesis& best = h.ranked.front();
        const double dt = std::abs(best.theta - tests[i].theta) / kDegree;
        const double dp = std::abs(best.phi - tests[i].phi) / kDegree;
        row.theta_mae += dt;
        row.phi_mae += dp;
        within += dt <= 10 && dp <= 10;
        row.theta.push_back(best.theta / kDegree);
        row.phi.push_back(best.phi / kDegree);
        angular.push_back(pose::angular_error(best.cMo, truth) / kDegree);
        position.push_back(pose::position_error(best.cMo, truth) * 1000);
        roll.push_back(pose::roll_error(best.cMo, truth) / kDegree);
      }
      row.milliseconds =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / tests.size();
      row.theta_mae /= tests.size();
      row.phi_mae /= tests.size();
      row.within = double(within) / tests.size();
      row.angular_median = median(angular);
      row.position_median = median(position);
      row.roll_median = median(roll);
      rows.push_back(std::move(row));
    }

    std::string md = "## The reference estimator on the half-way views (seed 4.2.3, fig. 4.9)\n\n`visatec-knowledge-experiments";
    for (int i = 1; i < argc; ++i) md += std::string(" ") + argv[i];
    md += "`: power socket, black velvet, " + std::to_string(width) + "x" + std::to_string(height) + ", fov " +
          fixed(fov_deg, 0) + " deg, distance " + fixed(distance, 2) + " m, antialias " + std::to_string(antialias) +
          "; " + std::to_string(base.views.size()) + " training views (theta 0-40, phi 0-180, 10 deg), " +
          std::to_string(tests.size()) + " test views (theta 5-35, phi 5-175).\n\n";
    md += "| estimator | theta MAE (deg) | phi MAE (deg) | theta and phi within 10 deg | median angular error of cMo (deg) | "
          "median roll error (deg) | median position error (mm) | ms per image |\n|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : rows)
      md += "| " + r.name + " | " + fixed(r.theta_mae, 2) + " | " + fixed(r.phi_mae, 2) + " | " + fixed(100 * r.within, 1) +
            " % | " + fixed(r.angular_median, 2) + " | " + fixed(r.roll_median, 2) + " | " + fixed(r.position_median, 1) +
            " | " + fixed(r.milliseconds, 1) + " |\n";
    md += "\nSeed (tensor doublets with mean-shift, 4.2.3): theta MAE 1.6 deg, phi MAE 1.8 deg.\n";

    // Fig. 4.9's look: truth and estimate over the test views.
    std::vector<plot::Series> series(4);
    series[0].title = "theta, truth";
    series[1].title = "theta, estimate";
    series[2].title = "phi, truth";
    series[3].title = "phi, estimate";
    for (std::size_t i = 0; i < tests.size(); ++i) {
      const double x = double(i);
      series[0].x.push_back(x), series[0].y.push_back(tests[i].theta / kDegree);
      series[1].x.push_back(x), series[1].y.push_back(rows[0].theta[i]);
      series[2].x.push_back(x), series[2].y.push_back(tests[i].phi / kDegree);
      series[3].x.push_back(x), series[3].y.push_back(rows[0].phi[i]);
    }
    plot::LinePlotOptions po;
    po.title = "Reference estimator on the half-way views (default configuration)";
    po.x_label = "test view (theta outer, phi inner)";
    po.y_label = "degrees";
    try {
      plot::write_line_plot(output / "half_way_views.png", series, po);
      md += "\n![theta and phi, truth and estimate](half_way_views.png)\n";
    } catch (const std::exception& e) {
      std::cerr << "visatec-knowledge-experiments: no plot: " << e.what() << "\n";
    }
    std::ofstream(output / "results.md") << md;
    std::cout << md;
  } catch (const std::exception& e) {
    std::cerr << "visatec-knowledge-experiments: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
