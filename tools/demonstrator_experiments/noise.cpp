// The noise experiment of multi-cue integration (seed 4.5.1-4.5.3, figs.
// 4.17, 4.19, 4.21): one view rendered once beside the optimal view, Gaussian
// pixel noise added to it `images` times with a fixed seed, and the angular
// error of cMo against the truth of each single estimator, of multi-cue
// integration between algorithms, and of history over 3 and 5 views (the
// camera fixed, so eq. 4.15 moves nothing), and of silhouette.Pose's
// refinement of the fused estimates as the demonstrator's loop refines them.
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "experiments.hpp"
#include "visatec/engine/progress_bar.hpp"
#include "visatec/fusion/multi_cue.hpp"
#include "visatec/fusion/pose_history.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/render_views.hpp"
#include "visatec/knowledge/training.hpp"
#include "visatec/knowledge/view_grid.hpp"
#include "visatec/plot/plot.hpp"
#include "visatec/pose/pose_errors.hpp"
#include "visatec/pose/pose_estimators.hpp"
#include "visatec/silhouette/silhouette_pose.hpp"
#include "visatec/silhouette/surface_model.hpp"

namespace fs = std::filesystem;

namespace visatec::experiments {

namespace {

// The angular error of the best hypothesis, degrees; NaN when there is none.
double angular_error_deg(const ObjectHypotheses& h, const Pose& truth) {
  return h.empty() ? NAN : pose::angular_error(h.ranked.front().cMo, truth) / kDegree;
}

std::vector<double> finite(const std::vector<double>& values) {
  std::vector<double> out;
  for (double v : values)
    if (std::isfinite(v)) out.push_back(v);
  return out;
}

// silhouette.Pose as the demonstrator's graph runs it (the node's defaults,
// `hypotheses: 2`): each of the two best hypotheses refined on the image's
// outline, the best fit kept. The camera never moves, so its fit over views
// (history_views) would fit the same view again: one view.
ObjectHypotheses refine_on_silhouette(const ObjectHypotheses& fused, const cv::Mat& image, const CameraModel& camera,
                                      const silhouette::SurfaceModel& model) {
  ObjectHypotheses out;
  const silhouette::SilhouettePoseOptions options;  // the node's defaults
  const silhouette::ImageOutline outline = silhouette::image_outline(image, camera, options.threshold, options.channel);
  for (std::size_t i = 0; i < fused.ranked.size() && i < 2; ++i) {
    const auto fit = silhouette::estimate_pose(outline, camera, model, fused.ranked[i].cMo, options);
    ObjectHypothesis h = fused.ranked[i];
    h.cMo = fit.cMo;
    h.confidence = fit.fit;
    h.algorithm = "silhouette_pose";
    out.ranked.push_back(h);
  }
  out.rank();
  return out;
}

}  // namespace

int run_noise_experiment(const NoiseSettings& s) {
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(s.knowledge);
  if (!base.optimal_view) throw std::runtime_error("the knowledge base '" + s.knowledge.string() + "' has no optimal view");
  fs::create_directories(s.output);
  knowledge::ViewLabel label = base.optimal_view->label;
  label.theta += s.offset_deg * kDegree;
  label.phi += s.offset_deg * kDegree;
  label.roll = s.roll_deg * kDegree;
  const Pose wMc = base.wMo * knowledge::half_sphere_view(label);
  const Pose truth = wMc.inverse() * base.wMo;
  CameraModel camera = base.camera;
  camera.wMc = wMc;

  sim::RenderOptions render;
  render.declarations = base.render.declarations;
  render.antialias_depth = base.render.antialias;
  render.light_a.on = base.render.light_a;
  render.light_b.on = base.render.light_b;
  spdlog::info("rendering the view theta {:.1f} phi {:.1f} roll {:.1f} deg at {:.3f} m", label.theta / kDegree,
               label.phi / kDegree, label.roll / kDegree, label.distance);
  const cv::Mat clean = knowledge::render_training_views(base.render.scene, base.camera, {wMc}, render).at(0);
  cv::imwrite((s.output / "view.png").string(), clean);

  const auto catalog = pose::pose_estimators();
  const std::vector<std::string> names_3d = {"tensor", "log_polar"};
  std::vector<std::unique_ptr<knowledge::TrainableEstimator>> estimators_3d;
  for (const auto& name : names_3d) estimators_3d.push_back(knowledge::load_estimator(s.knowledge, name, catalog));
  const auto two_d = knowledge::load_estimator(s.knowledge, "two_d", catalog);

  const silhouette::SurfaceModel model = silhouette::SurfaceModel::of_object(base.object);
  fusion::MultiCueOptions fuse;  // fusion.MultiCue's defaults but the rotation bandwidth
  fuse.rotation_bandwidth = s.rotation_bandwidth_deg * kDegree;
  fusion::PoseHistory history_3({0.7, 3}), history_5({0.7, 5});
  std::map<std::string, std::vector<double>> errors;  // degrees, per image
  const std::vector<std::string> columns = {"tensor", "log_polar", "two_d", "multi_cue_t_lp", "multi_cue_t_lp_2d",
                                            "history_3", "history_5", "silhouette_t_lp_2d", "silhouette_history_5"};
  cv::RNG random(s.seed);
  ProgressBar bar("noisy images");
  for (int i = 0; i < s.images; ++i) {
    cv::Mat noise(clean.size(), CV_32FC(clean.channels()));
    random.fill(noise, cv::RNG::NORMAL, 0.0, s.sigma);
    cv::Mat image;
    clean.convertTo(image, CV_32F);
    image += noise;
    image.convertTo(image, clean.type());  // rounds and saturates to 8 bits
    std::vector<ObjectHypotheses> estimates;
    for (std::size_t e = 0; e < estimators_3d.size(); ++e) {
      estimates.push_back(estimators_3d[e]->estimate(image, camera, 5));
      errors[names_3d[e]].push_back(angular_error_deg(estimates.back(), truth));
    }
    const ObjectHypotheses in_plane = two_d->estimate(image, camera, 5);
    errors["two_d"].push_back(angular_error_deg(in_plane, truth));
    std::vector<fusion::Cue> between;
    for (const auto& e : estimates) between.push_back({e, 1.0});
    // Fig. 4.21 is multi-cue between the tensor and log-polar algorithms, with and without history.
    errors["multi_cue_t_lp"].push_back(angular_error_deg(fusion::integrate_cues(between, camera, fuse), truth));
    std::vector<fusion::Cue> with_2d;
    for (auto& e : fusion::with_in_plane(estimates, &in_plane, camera)) with_2d.push_back({std::move(e), 1.0});
    const ObjectHypotheses fused_2d = fusion::integrate_cues(with_2d, camera, fuse);
    errors["multi_cue_t_lp_2d"].push_back(angular_error_deg(fused_2d, truth));
    ObjectHypotheses fused_history_5;
    for (auto [history, column] : {std::pair{&history_3, "history_3"}, std::pair{&history_5, "history_5"}}) {
      history->add(i, camera, estimates);
      ObjectHypotheses fused = fusion::integrate_cues(history->cues(), camera, fuse, history->current_weight());
      errors[column].push_back(angular_error_deg(fused, truth));
      if (history == &history_5) fused_history_5 = std::move(fused);
    }
    errors["silhouette_t_lp_2d"].push_back(angular_error_deg(refine_on_silhouette(fused_2d, image, camera, model), truth));
    errors["silhouette_history_5"].push_back(
        angular_error_deg(refine_on_silhouette(fused_history_5, image, camera, model), truth));
    bar.update(std::size_t(i + 1), std::size_t(s.images));
  }
  bar.finish();

  std::ofstream csv(s.output / "noise.csv");
  csv << "image";
  for (const auto& c : columns) csv << "," << c << "_angular_error_deg";
  csv << "\n";
  for (int i = 0; i < s.images; ++i) {
    csv << i;
    for (const auto& c : columns) csv << "," << fixed(errors[c][std::size_t(i)], 4);
    csv << "\n";
  }

  std::vector<plot::Series> single, fused;
  auto series = [&](const std::string& c) {
    plot::Series out{c, {}, {}};
    for (int i = 0; i < s.images; ++i)
      if (std::isfinite(errors[c][std::size_t(i)])) out.x.push_back(i), out.y.push_back(errors[c][std::size_t(i)]);
    return out;
  };
  for (const char* c : {"tensor", "log_polar", "two_d"}) single.push_back(series(c));
  for (const char* c : {"multi_cue_t_lp", "multi_cue_t_lp_2d", "history_3", "history_5", "silhouette_t_lp_2d",
                        "silhouette_history_5"})
    fused.push_back(series(c));
  try {
    plot::write_line_plot(s.output / "fig_4_17_single.png", single,
                          {"single algorithms on noisy images of one view (fig. 4.17)", "image", "angular error, deg"});
    plot::write_line_plot(s.output / "fig_4_19_4_21_fused.png", fused,
                          {"multi-cue between algorithms and over 3 / 5 views (figs. 4.19, 4.21)", "image",
                           "angular error, deg"});
  } catch (const std::exception& e) {
    spdlog::warn("{}", e.what());
  }

  std::ostringstream md;
  const double base_mean = mean(finite(errors["multi_cue_t_lp"])), base_std = standard_deviation(finite(errors["multi_cue_t_lp"]));
  md << "# Noise experiment\n\n" << s.images << " images of one view (theta " << fixed(label.theta / kDegree, 1)
     << ", phi " << fixed(label.phi / kDegree, 1) << ", roll " << fixed(label.roll / kDegree, 1)
     << " deg: the optimal view + " << fixed(s.offset_deg, 1) << " deg in theta and phi), Gaussian pixel noise sigma "
     << fixed(s.sigma, 2) << " grey levels, seed " << s.seed << ", multi-cue rotation bandwidth "
     << fixed(s.rotation_bandwidth_deg, 2) << " deg. Angular error of the best hypothesis's cMo against the "
     << "truth, degrees. Reductions against multi-cue T+LP (the seed's fig. 4.21 baseline; seed with 5 views: mean -42 %, "
        "std -87 %).\n\n"
     << "| estimate | found | mean | std | max | mean vs T+LP | std vs T+LP |\n|---|---|---|---|---|---|---|\n";
  for (const auto& c : columns) {
    const auto v = finite(errors[c]);
    const double m = mean(v), d = standard_deviation(v);
    md << "| " << c << " | " << v.size() << "/" << s.images << " | " << fixed(m, 3) << " | " << fixed(d, 3) << " | "
       << fixed(maximum(v), 3) << " | " << fixed(100 * (m / base_mean - 1), 0) << " % | "
       << fixed(100 * (d / base_std - 1), 0) << " % |\n";
  }
  std::ofstream(s.output / "results.md") << md.str();
  std::cout << md.str();
  return 0;
}

}  // namespace visatec::experiments
