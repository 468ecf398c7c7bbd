// visatec-pose-experiments: every trainable pose estimator of the catalog
// (pose::pose_estimators()) on the seed's tests. Trains the power socket on
// theta 0-40, phi 0-180 in 10 deg steps (seed 4.2.3) and runs the estimators
// named by --estimators on test sets rendered once and cached on disk:
//
//   half_way      the seed's "worst case" views half-way between training views
//                 (theta 5-35, phi 5-175): fig. 4.9, the MAE of theta and phi
//   validation    other off-grid views (theta 8, 18, 28; phi 3-163), for tuning
//                 without touching the test views
//   pole          views at and near the pole turned in-plane (the 2D algorithm's case)
//   light_2, background_2..4, clutter_1, clutter_2, scale_0.8, scale_1.25
//                 robustness (seed 6.3, fig. 4.11) on a subset of off-grid views
//   three_sockets three sockets in one image: do the first three hypotheses
//                 fall on three different sockets (fig. 4.10)? At 0.45 m, and
//                 three_sockets_0.6m: further apart at 0.6 m
//   empty         no object: is any hypothesis above --threshold?
//
// Writes per estimator and set a CSV (one row a view), per estimator a plot of
// the half-way views like fig. 4.9, and results.md with the summary tables.
// --optimal-view chooses the optimal view (seed 6.1.2, optimal_view.hpp) and
// records it in the knowledge base.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "visatec/engine/progress_bar.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/render_views.hpp"
#include "visatec/knowledge/training.hpp"
#include "visatec/plot/plot.hpp"
#include "visatec/pose/log_polar_estimator.hpp"
#include "visatec/pose/optimal_view.hpp"
#include "visatec/pose/pose_errors.hpp"
#include "visatec/pose/pose_estimators.hpp"
#include "visatec/pose/tensor_estimator.hpp"

using namespace visatec;
using namespace visatec::knowledge;
namespace fs = std::filesystem;

namespace {

constexpr double kDegree = M_PI / 180.0;

enum class Kind { pose, three_objects, empty };

// The sockets of sim/scenes/three_sockets_close.pov and three_sockets.pov: x,
// y (metres), yaw (degrees).
using Placements = std::array<std::array<double, 3>, 3>;
const Placements kThreeSocketsClose = {{{0.015, 0.085, -10}, {0.06, -0.015, -15}, {-0.065, -0.055, -50}}};
const Placements kThreeSocketsApart = {{{-0.09, 0.05, 20}, {0.1, 0.04, -35}, {0, -0.06, 80}}};

struct TestSet {
  std::string name;
  std::string description;
  Kind kind = Kind::pose;
  fs::path scene;                               // empty: the knowledge base's
  std::map<std::string, double> declarations;  // over the knowledge base's
  bool light_b = true;
  Placements objects{};  // three_objects: where the scene's objects are
  std::vector<ViewLabel> views;
  std::vector<cv::Mat> images;
};

std::vector<ViewLabel> grid_labels(std::vector<double> thetas, std::vector<double> phis, double distance) {
  std::vector<ViewLabel> out;
  for (double t : thetas)
    for (double p : phis) out.push_back({t * kDegree, p * kDegree, 0.0, distance});
  return out;
}

std::vector<double> range(double from, double to, double step) {
  std::vector<double> out;
  for (double x = from; x <= to + 1e-9; x += step) out.push_back(x);
  return out;
}

std::vector<TestSet> test_sets(double distance, const fs::path& scenes) {
  std::vector<TestSet> sets;
  auto add = [&sets](std::string name, std::string description, std::vector<ViewLabel> views) -> TestSet& {
    TestSet s;
    s.name = std::move(name);
    s.description = std::move(description);
    s.views = std::move(views);
    sets.push_back(std::move(s));
    return sets.back();
  };
  add("half_way", "half-way views, theta 5-35, phi 5-175 (seed 4.2.3)", grid_labels(range(5, 35, 10), range(5, 175, 10), distance));
  add("validation", "off-grid views theta 8, 18, 28, phi 3-163 step 20 (for tuning)",
      grid_labels({8, 18, 28}, range(3, 163, 20), distance));
  // The 2D algorithm's case (state 4 near the optimal view): at the pole the
  // views of different phi are in-plane turns of one another; at theta 3 and
  // 6 deg a small tilt is added, which the 2D algorithm does not model.
  add("pole", "at and near the pole: theta 0, 3, 6, phi 15-345 step 30 (in-plane turns)",
      grid_labels({0, 3, 6}, range(15, 345, 30), distance));
  const auto robust = grid_labels({15, 25, 35}, range(15, 165, 30), distance);
  add("light_2", "light 2: lamp A on, B off", robust).light_b = false;
  for (int b : {2, 3, 4}) {
    const char* names[] = {"", "", "conveyor belt", "calibration plate", "cardboard with tape"};
    add("background_" + std::to_string(b), std::string("background ") + std::to_string(b) + " (" + names[b] + ")", robust)
        .declarations["Background"] = b;
  }
  add("clutter_1", "clutter 1: surrounded, no occlusion", robust).declarations["Clutter"] = 1;
  add("clutter_2", "clutter 2: surrounded, a screwdriver across the socket", robust).declarations["Clutter"] = 2;
  add("scale_0.8", "scale 0.8 (camera at 1.25 x the training distance)",
      grid_labels({15, 25, 35}, range(15, 165, 30), distance / 0.8));
  add("scale_1.25", "scale 1.25 (camera at 0.8 x the training distance)",
      grid_labels({15, 25, 35}, range(15, 165, 30), distance / 1.25));
  // Fig. 4.10 at the trained size (0.45 m: 0.89 times the training size,
  // inside the tensor estimator's trained sizes 0.87-1.15), and the sockets
  // further apart at 0.6 m (0.67 times, outside them).
  TestSet& three = add("three_sockets", "three sockets close together in one image (fig. 4.10), camera at 0.45 m",
                       grid_labels({0, 15, 30}, {0, 60, 120}, 0.45));
  three.kind = Kind::three_objects;
  three.scene = scenes / "three_sockets_close.pov";
  three.objects = kThreeSocketsClose;
  TestSet& apart = add("three_sockets_0.6m", "three sockets apart in one image, camera at 0.6 m (scale 0.67)",
                       grid_labels({0, 15, 30}, {0, 60, 120}, 0.6));
  apart.kind = Kind::three_objects;
  apart.scene = scenes / "three_sockets.pov";
  apart.objects = kThreeSocketsApart;
  TestSet& empty = add("empty", "no object on black velvet", grid_labels({0, 20, 40}, {0, 90}, distance));
  empty.kind = Kind::empty;
  empty.declarations["Object"] = 0;
  return sets;
}

std::string labels_text(const std::vector<ViewLabel>& views) {
  std::ostringstream out;
  out.precision(17);
  for (const ViewLabel& v : views) out << v.theta << " " << v.phi << " " << v.roll << " " << v.distance << "\n";
  return out.str();
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Loads the set's cached views or renders them (all of them when the cache was
// made for other labels or settings).
void load_or_render(TestSet& set, const KnowledgeBase& base, const sim::RenderOptions& render, const fs::path& cache) {
  const fs::path scene = set.scene.empty() ? base.render.scene : set.scene;
  const std::string key = labels_text(set.views) + "scene " + scene.string() + " " +
                          std::to_string(std::hash<std::string>{}(read_text(scene))) + "\n" + [&] {
                            std::string d;
                            for (const auto& [k, v] : set.declarations) d += k + "=" + std::to_string(v) + "\n";
                            return d;
                          }() + "light_b " + std::to_string(set.light_b) + "\n";
  const fs::path folder = cache / set.name;
  bool fresh = read_text(folder / "views.txt") == key;
  set.images.assign(set.views.size(), cv::Mat());
  if (fresh)
    for (std::size_t i = 0; i < set.views.size() && fresh; ++i) {
      set.images[i] = cv::imread((folder / (std::to_string(i) + ".png")).string());
      fresh = !set.images[i].empty();
    }
  if (fresh) return;
  fs::remove_all(folder);
  fs::create_directories(folder);
  std::vector<Pose> wMc;
  for (const ViewLabel& v : set.views) wMc.push_back(base.wMo * half_sphere_view(v));
  sim::RenderOptions options = render;
  options.declarations = base.render.declarations;
  for (const auto& [k, v] : set.declarations) options.declarations[k] = v;
  options.light_b.on = set.light_b;
  ProgressBar bar("render " + set.name);
  set.images = render_training_views(set.scene.empty() ? base.render.scene : set.scene, base.camera, wMc, options,
                                     [&bar](std::size_t d, std::size_t t) { bar.update(d, t); });
  for (std::size_t i = 0; i < set.images.size(); ++i)
    cv::imwrite((folder / (std::to_string(i) + ".png")).string(), set.images[i]);
  std::ofstream(folder / "views.txt") << key;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

struct Summary {
  std::string estimator, set;
  std::size_t views = 0, found = 0;
  double theta_mae = 0, phi_mae = 0, phi_mae_off_pole = 0, within = 0;
  double direction_mae = 0;  // the angle between the true and the estimated viewing direction (theta, phi)
  double angular_median = NAN, position_median = NAN, scale_error_median = NAN;
  double milliseconds = 0;
  double success = NAN;         // three sockets: share of images with three different sockets first; empty: share clean
  double max_confidence = NAN;  // empty
  double all_found = NAN;       // three sockets: share of images with every socket among the hypotheses
  std::vector<double> theta, phi;  // estimates, degrees (half_way plot)
};

Summary evaluate(const TrainableEstimator& estimator, const std::string& label, const TestSet& set,
                 const KnowledgeBase& base, double threshold, const fs::path& csv_file) {
  Summary s;
  s.estimator = label;
  s.set = set.name;
  s.views = set.views.size();
  std::ofstream csv(csv_file);
  std::ofstream hypotheses_csv;
  if (set.kind == Kind::three_objects) {
    fs::path file = csv_file;
    hypotheses_csv.open(file.replace_filename(set.name + "_hypotheses.csv"));
    hypotheses_csv << "view,rank,u,v,theta_deg,phi_deg,alpha_deg,scale,confidence,closest_socket,closest_socket_px,"
                      "on_socket\n";
  }
  csv << "view,theta_deg,phi_deg,distance_m,hypotheses,est_theta_deg,est_phi_deg,est_alpha_deg,est_scale,est_u,est_v,"
         "confidence,theta_error_deg,phi_error_deg,angular_error_deg,position_error_mm,ms\n";
  std::vector<double> angular, position, scale_errors;
  std::size_t within = 0, off_pole = 0, successes = 0, all_found = 0;
  double total_ms = 0;
  s.max_confidence = 0;
  for (std::size_t i = 0; i < set.views.size(); ++i) {
    const ViewLabel& label = set.views[i];
    const Pose wMc = base.wMo * half_sphere_view(label);
    const auto start = std::chrono::steady_clock::now();
    const ObjectHypotheses h = estimator.estimate(set.images[i], base.camera, 5);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    total_ms += ms;
    csv << i << "," << label.theta / kDegree << "," << label.phi / kDegree << "," << label.distance << "," << h.ranked.size();
    if (set.kind == Kind::empty) {
      const double best = h.empty() ? 0.0 : h.ranked.front().confidence;
      s.max_confidence = std::max(s.max_confidence, best);
      successes += best < threshold;
    }
    if (set.kind == Kind::three_objects) {
      // Each of the first three hypotheses within 15 % of the image width of a
      // socket's reference point, and all three on different sockets; every
      // hypothesis, the socket it is on and how far, in the hypotheses CSV.
      const Pose cMw = wMc.inverse();
      std::set<int> hit, anywhere;
      for (std::size_t k = 0; k < h.ranked.size(); ++k) {
        const ObjectHypothesis& x = h.ranked[k];
        int nearest = -1, closest = 0;
        double best = 0.15 * base.camera.width, closest_px = INFINITY;
        for (int o = 0; o < 3; ++o) {
          const Eigen::Vector3d world = base.wMo.to_isometry() * Eigen::Vector3d(set.objects[o][0], set.objects[o][1], 0);
          const cv::Point2d p = base.camera.project(cMw.to_isometry() * world);
          const double d = std::hypot(x.u - p.x, x.v - p.y);
          if (d < best) best = d, nearest = o;
          if (d < closest_px) closest_px = d, closest = o;
        }
        if (nearest >= 0 && k < 3) hit.insert(nearest);
        if (nearest >= 0) anywhere.insert(nearest);
        hypotheses_csv << i << "," << k << "," << x.u << "," << x.v << "," << x.theta / kDegree << "," << x.phi / kDegree
                       << "," << x.alpha / kDegree << "," << x.scale << "," << x.confidence << "," << closest << ","
                       << closest_px << "," << nearest << "\n";
      }
      successes += hit.size() == 3;
      all_found += anywhere.size() == 3;
    }
    if (h.empty()) {
      csv << ",,,,,,,,,,,," << ms << "\n";
      if (set.kind == Kind::pose)
        s.theta_mae += 90, s.phi_mae += 180, s.direction_mae += 90,
            s.phi_mae_off_pole += label.theta >= 14.9 * kDegree ? 180 : 0;
      off_pole += label.theta >= 14.9 * kDegree;
      s.theta.push_back(NAN), s.phi.push_back(NAN);
      continue;
    }
    ++s.found;
    const ObjectHypothesis& best = h.ranked.front();
    const Pose truth = wMc.inverse() * base.wMo;
    const double dt = std::abs(best.theta - label.theta) / kDegree;
    const double dp = std::abs(std::remainder(best.phi - label.phi, 2 * M_PI)) / kDegree;
    const double angle = pose::angular_error(best.cMo, truth) / kDegree, metres = pose::position_error(best.cMo, truth);
    csv << "," << best.theta / kDegree << "," << best.phi / kDegree << "," << best.alpha / kDegree << "," << best.scale
        << "," << best.u << "," << best.v << "," << best.confidence << "," << dt << "," << dp << "," << angle << ","
        << metres * 1000 << "," << ms << "\n";
    s.theta.push_back(best.theta / kDegree), s.phi.push_back(best.phi / kDegree);
    if (set.kind != Kind::pose) continue;
    s.theta_mae += dt;
    s.direction_mae += std::acos(std::clamp(std::cos(best.theta) * std::cos(label.theta) +
                                                std::sin(best.theta) * std::sin(label.theta) * std::cos(best.phi - label.phi),
                                            -1.0, 1.0)) /
                       kDegree;
    s.phi_mae += dp;
    if (label.theta >= 14.9 * kDegree) s.phi_mae_off_pole += dp, ++off_pole;
    within += dt <= 10 && dp <= 10;
    angular.push_back(angle);
    position.push_back(metres * 1000);
    const double true_scale = base.views.front().label.distance / label.distance;
    scale_errors.push_back(std::abs(best.scale / true_scale - 1));
  }
  const double n = double(std::max<std::size_t>(1, s.views));
  s.milliseconds = total_ms / n;
  if (set.kind == Kind::pose) {
    s.theta_mae /= n;
    s.direction_mae /= n;
    s.phi_mae /= n;
    s.phi_mae_off_pole = off_pole ? s.phi_mae_off_pole / double(off_pole) : NAN;
    s.within = double(within) / n;
    s.angular_median = median(angular);
    s.position_median = median(position);
    s.scale_error_median = median(scale_errors);
  } else {
    s.success = double(successes) / n;
    s.all_found = double(all_found) / n;
  }
  return s;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The trainable pose estimators on the seed's tests (VISATEC report 4.2.3, 6.3, 6.1.2)"};
  fs::path output = "pose-experiments";
  const fs::path scenes = fs::path(VISATEC_SOURCE_DIR) / "sim/scenes";
  fs::path scene = scenes / "workplace.pov";
  std::string povray = "povray", estimators_text, sets_text, retrain_text;
  int width = 320, height = 240, antialias = 0;
  double fov_deg = 40, distance = 0.4, threshold = 0.5;
  bool optimal_view = false, rank_by_location = true;
  double tensor_max_alpha_deg = 0;
  const pose::OptimalViewCriterion criterion = pose::OptimalViewCriterion::error;
  app.add_option("-o,--output", output, "output folder: results.md, CSVs, plots, the knowledge base and the test views");
  app.add_option("--estimators", estimators_text, "comma-separated estimators of the catalog (default: all)");
  app.add_option("--sets", sets_text, "comma-separated test sets (default: all)");
  app.add_option("--retrain", retrain_text, "comma-separated estimators whose database is rebuilt from the views");
  app.add_option("--threshold", threshold, "confidence an empty image's hypotheses must stay below")->check(CLI::Range(0.0, 1.0));
  app.add_flag("--optimal-view", optimal_view,
               "choose the optimal view (seed 6.1.2, lowest angular error on test views between the training views) "
               "and record it in the knowledge base");
  app.add_option("--tensor-max-alpha", tensor_max_alpha_deg,
                 "also run the tensor estimator with in-plane rotations limited to +-DEG (an upright object, as the "
                 "test views are), as the row 'tensor_upright'")
      ->check(CLI::Range(0.0, 180.0));
  app.add_flag("--rank-by-location,!--no-rank-by-location", rank_by_location,
               "rank the tensor and log-polar estimators' hypotheses by location (pose::rank_by_location, the "
               "default here; the estimators' own default is off)");
  app.add_option("--scene", scene, "the workplace scene")->check(CLI::ExistingFile);
  app.add_option("--povray", povray, "the povray program");
  app.add_option("--width", width, "image width, pixels")->check(CLI::Range(32, 4096));
  app.add_option("--height", height, "image height, pixels")->check(CLI::Range(24, 4096));
  app.add_option("--fov", fov_deg, "horizontal field of view, degrees")->check(CLI::Range(1.0, 170.0));
  app.add_option("--distance", distance, "camera distance from the reference point, metres")->check(CLI::PositiveNumber);
  app.add_option("--antialias", antialias, "POV-Ray antialias depth (0: one ray a pixel)")->check(CLI::Range(0, 9));
  CLI11_PARSE(app, argc, argv);

  try {
    const EstimatorCatalog catalog = pose::pose_estimators();
    std::vector<std::string> names = estimators_text.empty() ? catalog.names() : split(estimators_text);
    for (const auto& name : names) catalog.make(name, "power_socket");  // unknown names fail here, listing the known

    TrainingSettings s;
    s.knowledge = output / "power_socket";
    s.object = "power_socket";
    s.scene = scene;
    s.camera = CameraModel::from_fov(width, height, fov_deg * kDegree);
    s.grid.distance = distance;
    s.render.povray = povray;
    s.render.antialias_depth = antialias;
    s.catalog = catalog;
    s.estimators = names;
    if (fs::exists(manifest_file(s.knowledge)) && !retrain_text.empty()) {
      KnowledgeBase base = read_knowledge_base(s.knowledge);
      for (const auto& name : split(retrain_text))
        std::erase_if(base.estimators, [&name](const TrainedEstimator& e) { return e.name == name; });
      write_knowledge_files(s.knowledge, base);
    }
    {
      ProgressBar bar("training views");
      s.progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
      train_object(s);
    }
    const KnowledgeBase base = read_knowledge_base(s.knowledge);

    std::vector<TestSet> sets = test_sets(distance, scenes);
    if (!sets_text.empty()) {
      const auto wanted = split(sets_text);
      for (const auto& w : wanted)
        if (std::none_of(sets.begin(), sets.end(), [&w](const TestSet& t) { return t.name == w; }))
          throw std::runtime_error("no test set '" + w + "'");
      std::erase_if(sets, [&wanted](const TestSet& t) { return std::find(wanted.begin(), wanted.end(), t.name) == wanted.end(); });
    }
    const fs::path cache = output / ("views_" + std::to_string(width) + "x" + std::to_string(height) + "_aa" +
                                     std::to_string(antialias));
    for (TestSet& set : sets) load_or_render(set, base, s.render, cache);

    std::vector<std::unique_ptr<TrainableEstimator>> estimators;
    std::vector<std::string> labels;
    for (const auto& name : names) {
      estimators.push_back(load_estimator(s.knowledge, name, catalog));
      labels.push_back(name);
      if (auto* t = dynamic_cast<pose::TensorEstimator*>(estimators.back().get())) {
        t->set_rank_by_location(rank_by_location);
        spdlog::info("tensor: object radius {:.1f} px at the training size", t->object_radius());
      }
      if (auto* l = dynamic_cast<pose::LogPolarEstimator*>(estimators.back().get())) {
        l->set_rank_by_location(rank_by_location);
        spdlog::info("log_polar: object radius {:.1f} px at the training size", l->object_radius());
      }
      if (name == pose::TensorEstimator::kName && tensor_max_alpha_deg > 0) {
        auto upright = load_estimator(s.knowledge, name, catalog);
        auto& tensor = dynamic_cast<pose::TensorEstimator&>(*upright);
        pose::TensorEstimatorOptions o = tensor.options();
        o.max_alpha = tensor_max_alpha_deg * kDegree;
        tensor.set_options(o);
        tensor.set_rank_by_location(rank_by_location);
        estimators.push_back(std::move(upright));
        labels.push_back("tensor_upright");
      }
    }

    std::vector<Summary> summaries;
    for (std::size_t e = 0; e < estimators.size(); ++e) {
      fs::create_directories(output / labels[e]);
      for (const TestSet& set : sets) {
        summaries.push_back(evaluate(*estimators[e], labels[e], set, base, threshold, output / labels[e] / (set.name + ".csv")));
        spdlog::info("{} on {}: theta MAE {:.2f}, phi MAE {:.2f}", labels[e], set.name, summaries.back().theta_mae,
                     summaries.back().phi_mae);
      }
    }

    std::string command = "visatec-pose-experiments";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    std::string md = "## Pose estimators on the seed's tests\n\n`" + command + "`: power socket, black velvet, " +
                     std::to_string(width) + "x" + std::to_string(height) + ", fov " + fixed(fov_deg, 0) +
                     " deg, distance " + fixed(distance, 2) + " m, antialias " + std::to_string(antialias) + "; " +
                     std::to_string(base.views.size()) + " training views (theta 0-40, phi 0-180, 10 deg).\n\n";
    md += "| estimator | test set | views | found | theta MAE (deg) | phi MAE (deg) | phi MAE, theta >= 15 (deg) | "
          "viewing-direction MAE (deg) | theta and phi within 10 deg | median angular error of cMo (deg) | median position error (mm) | "
          "median scale error | ms per image |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Summary& r : summaries) {
      if (!std::isnan(r.success)) continue;
      md += "| " + r.estimator + " | " + r.set + " | " + std::to_string(r.views) + " | " + std::to_string(r.found) + " | " +
            fixed(r.theta_mae, 2) + " | " + fixed(r.phi_mae, 2) + " | " + fixed(r.phi_mae_off_pole, 2) + " | " + fixed(r.direction_mae, 2) + " | " +
            fixed(100 * r.within, 1) + " % | " + fixed(r.angular_median, 2) + " | " + fixed(r.position_median, 1) +
            " | " + fixed(100 * r.scale_error_median, 1) + " % | " + fixed(r.milliseconds, 1) + " |\n";
    }
    md += "\nMissing hypotheses count as 90 deg (theta and viewing direction) and 180 deg (phi) in the MAE.\n\n";
    md += "| estimator | test set | images | result |\n|---|---|---|---|\n";
    for (const Summary& r : summaries) {
      if (std::isnan(r.success)) continue;
      const std::string what = r.set == "empty"
                                   ? fixed(100 * r.success, 0) + " % without a hypothesis of confidence >= " +
                                         fixed(threshold, 2) + " (highest " + fixed(r.max_confidence, 2) + ")"
                                   : fixed(100 * r.success, 0) + " % with the first three hypotheses on three different sockets (" +
                                         fixed(100 * r.all_found, 0) + " % with every socket among the hypotheses)";
      md += "| " + r.estimator + " | " + r.set + " | " + std::to_string(r.views) + " | " + what + " |\n";
    }
    md += "\nTest sets:\n\n";
    for (const TestSet& set : sets) md += "- `" + set.name + "`: " + set.description + ", " + std::to_string(set.views.size()) + " views\n";
    md += "\nSeed (tensor doublets with mean-shift, 4.2.3): theta MAE 1.6 deg, phi MAE 1.8 deg on the half-way views.\n";

    // Fig. 4.9's look per estimator: truth and estimate along the half-way views.
    for (const Summary& r : summaries) {
      if (r.set != "half_way") continue;
      const TestSet& set = *std::find_if(sets.begin(), sets.end(), [](const TestSet& t) { return t.name == "half_way"; });
      std::vector<plot::Series> series(4);
      series[0].title = "theta, truth";
      series[1].title = "theta, estimate";
      series[2].title = "phi, truth";
      series[3].title = "phi, estimate";
      for (std::size_t i = 0; i < set.views.size(); ++i) {
        const double x = double(i);
        series[0].x.push_back(x), series[0].y.push_back(set.views[i].theta / kDegree);
        series[2].x.push_back(x), series[2].y.push_back(set.views[i].phi / kDegree);
        if (std::isfinite(r.theta[i])) series[1].x.push_back(x), series[1].y.push_back(r.theta[i]);
        if (std::isfinite(r.phi[i])) series[3].x.push_back(x), series[3].y.push_back(r.phi[i]);
      }
      plot::LinePlotOptions po;
      po.title = r.estimator + " on the half-way views (theta MAE " + fixed(r.theta_mae, 2) + ", phi MAE " +
                 fixed(r.phi_mae, 2) + " deg)";
      po.x_label = "test view (theta outer 5-35, phi inner 5-175)";
      po.y_label = "degrees";
      const fs::path png = output / r.estimator / "half_way.png";
      try {
        plot::write_line_plot(png, series, po);
        md += "\n![" + r.estimator + ": theta and phi, truth and estimate](" + r.estimator + "/half_way.png)\n";
      } catch (const std::exception& e) {
        std::cerr << "visatec-pose-experiments: no plot: " << e.what() << "\n";
      }
    }

    if (optimal_view) {
      // The candidates between the training views (the middle of every grid
      // cell), as knowledge.Train's optimal view search.
      TestSet between;
      between.name = "optimal_view_tests";
      between.views = pose::views_between_training_views(base);
      load_or_render(between, base, s.render, cache);
      std::vector<pose::ViewTrial> trials;
      std::vector<const TrainableEstimator*> pointers;
      for (std::size_t e = 0; e < estimators.size(); ++e)
        if (labels[e] == estimators[e]->name()) pointers.push_back(estimators[e].get());
      std::vector<pose::TestView> tests;
      for (std::size_t i = 0; i < between.views.size(); ++i)
        tests.push_back({i, between.images[i], (base.wMo * half_sphere_view(between.views[i])).inverse() * base.wMo});
      const pose::OptimalViews chosen = pose::choose_optimal_views(pose::run_view_trials(pointers, tests, base.camera), criterion);
      knowledge::record_optimal_view(s.knowledge, between.views.at(chosen.overall.view),
                                     between.images.at(chosen.overall.view));
      md += "\n### Optimal view (seed 6.1.2)\n\nEach estimator on a test view in the middle of every cell of the "
            "training grid (half a step off in theta and phi); the optimal view has the lowest angular error of cMo "
            "(ties: the higher confidence); overall: the best estimator's. Recorded in knowledge.yaml with its "
            "render.\n\n| estimator | candidate | theta (deg) | phi (deg) | "
            "angular error (deg) | confidence |\n|---|---|---|---|---|---|\n";
      auto row = [&between](const std::string& who, const pose::OptimalViewChoice& c) {
        const ViewLabel& v = between.views.at(c.view);
        return "| " + who + " | " + std::to_string(c.view) + " | " + fixed(v.theta / kDegree, 0) + " | " +
               fixed(v.phi / kDegree, 0) + " | " + fixed(c.error / kDegree, 2) + " | " + fixed(c.confidence, 2) + " |\n";
      };
      for (const auto& [name, c] : chosen.per_estimator) md += row(name, c);
      md += row("overall (" + chosen.overall.estimator + ")", chosen.overall);
    }

    std::ofstream(output / "results.md") << md;
    std::cout << md;
  } catch (const std::exception& e) {
    std::cerr << "visatec-pose-experiments: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
