#include "visatec/pose/tensor_estimator.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <map>
#include <set>

#include <opencv2/imgproc.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "visatec/cluster/mean_shift.hpp"
#include "visatec/knowledge/database_file.hpp"
#include "visatec/knowledge/grey_image.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/pose/location_ranking.hpp"
#include "visatec/pose/similarity_2d.hpp"
#include "visatec/pose/view_interpolation.hpp"

namespace visatec::pose {

namespace {

constexpr double kPi = 3.14159265358979323846;
using knowledge::KnowledgeError;

features::TensorDoublets image_doublets(const cv::Mat& grey, const TensorEstimatorOptions& options) {
  features::SceneTensorOptions feature_options = options.features;
  if (options.max_features > 0) feature_options.max_keypoints = options.max_features;
  const features::SceneTensorFeatures features = features::detect_scene_tensor_features(grey, feature_options);
  return features::tensor_doublets(features, options.doublets);
}

void write_options(knowledge::DatabaseWriter& w, const TensorEstimatorOptions& o) {
  const features::SceneTensorOptions& f = o.features;
  for (double x : {f.derivative_sigma, f.integration_sigma, f.sigma, f.x0, f.l0, f.threshold, f.max_crossing_distance,
                   f.min_line_angle, f.min_separation})
    w.f64(x);
  for (int x : {f.max_keypoints, f.refine_iterations, f.grid_step, o.doublets.neighbours, o.max_features, o.matches})
    w.u32(std::uint32_t(x));
  for (double x : {o.doublets.min_distance, o.doublets.max_distance, o.max_match_distance, o.min_scale, o.max_scale,
                   o.max_alpha, o.bandwidths.direction, o.bandwidths.alpha, o.bandwidths.position,
                   o.bandwidths.log_scale, o.phi_bandwidth, o.half_confidence_votes})
    w.f64(x);
  w.u64(o.min_votes);
  w.u32(o.weigh_matches ? 1 : 0);
  w.f64(o.min_separation);
  w.u32(std::uint32_t(o.training_scale_steps));
  w.f64(o.training_scale_ratio);
  const ViewPatchOptions& p = o.patches;
  w.u32(std::uint32_t(p.size));
  w.u32(std::uint32_t(p.iterations));
  for (double x : {p.step, p.blur, p.max_offset, p.min_correlation}) w.f64(x);
  w.u32(o.refine_views ? 1 : 0);
  w.u32(std::uint32_t(o.refine_phi_starts));
  w.f64(o.pole_theta);
}

TensorEstimatorOptions read_options(knowledge::DatabaseReader& r) {
  TensorEstimatorOptions o;
  features::SceneTensorOptions& f = o.features;
  for (double* x : {&f.derivative_sigma, &f.integration_sigma, &f.sigma, &f.x0, &f.l0, &f.threshold,
                    &f.max_crossing_distance, &f.min_line_angle, &f.min_separation})
    *x = r.f64();
  for (int* x : {&f.max_keypoints, &f.refine_iterations, &f.grid_step, &o.doublets.neighbours, &o.max_features, &o.matches})
    *x = int(r.u32());
  for (double* x : {&o.doublets.min_distance, &o.doublets.max_distance, &o.max_match_distance, &o.min_scale,
                    &o.max_scale, &o.max_alpha, &o.bandwidths.direction, &o.bandwidths.alpha, &o.bandwidths.position,
                    &o.bandwidths.log_scale, &o.phi_bandwidth, &o.half_confidence_votes})
    *x = r.f64();
  o.min_votes = std::size_t(r.u64());
  o.weigh_matches = r.u32() != 0;
  o.min_separation = r.f64();
  o.training_scale_steps = int(r.u32());
  o.training_scale_ratio = r.f64();
  ViewPatchOptions& p = o.patches;
  p.size = int(r.u32());
  p.iterations = int(r.u32());
  for (double* x : {&p.step, &p.blur, &p.max_offset, &p.min_correlation}) *x = r.f64();
  o.refine_views = r.u32() != 0;
  o.refine_phi_starts = int(r.u32());
  o.pole_theta = r.f64();
  return o;
}

std::vector<double> training_scales(const TensorEstimatorOptions& o) {
  if (o.training_scale_steps == 0) return {1.0};
  std::vector<double> out;
  for (int k = -o.training_scale_steps; k <= o.training_scale_steps; ++k)
    out.push_back(std::pow(o.training_scale_ratio, double(k)));
  return out;
}

}  // namespace

std::string check_tensor_options(const TensorEstimatorOptions& o) {
  auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  if (o.matches < 1 || o.matches > 1000) return "matches must be within 1..1000";
  if (o.max_features < 0) return "max_features must not be negative";
  if (!positive(o.max_match_distance)) return "max_match_distance must be positive";
  if (!(positive(o.min_scale) && o.max_scale > o.min_scale && std::isfinite(o.max_scale)))
    return "need 0 < min_scale < max_scale";
  const PoseVoteBandwidths& b = o.bandwidths;
  if (!positive(o.phi_bandwidth) || o.phi_bandwidth > kPi / 2) return "phi_bandwidth must be within (0, 90 deg]";
  for (double x : {b.direction, b.alpha, b.position, b.log_scale})
    if (!positive(x)) return "every bandwidth must be positive";
  if (b.alpha > kPi / 2 || b.direction > kPi / 2) return "angle bandwidths must be at most 90 deg";
  if (!positive(o.half_confidence_votes)) return "half_confidence_votes must be positive";
  if (!(o.max_alpha > 0 && o.max_alpha <= kPi)) return "max_alpha must be within (0, pi]";
  if (!(o.min_separation >= 0 && std::isfinite(o.min_separation))) return "min_separation must be a distance";
  if (o.training_scale_steps < 0 || o.training_scale_steps > 4) return "training_scale_steps must be within 0..4";
  if (!(o.training_scale_ratio > 1.0 && o.training_scale_ratio <= 2.0)) return "training_scale_ratio must be within (1, 2]";
  const ViewPatchOptions& p = o.patches;
  if (p.size < 8 || p.size > 256) return "patches.size must be within 8..256";
  if (!positive(p.step) || !(p.blur >= 0 && std::isfinite(p.blur))) return "patches need a positive step and a blur >= 0";
  if (p.iterations < 1 || p.iterations > 100) return "patches.iterations must be within 1..100";
  if (!positive(p.max_offset) || !(p.min_correlation >= -1 && p.min_correlation <= 1))
    return "patches need max_offset > 0 and min_correlation within [-1, 1]";
  if (o.refine_phi_starts < 0 || o.refine_phi_starts > 9) return "refine_phi_starts must be within 0..9";
  if (!(o.pole_theta >= 0 && o.pole_theta <= kPi / 2)) return "pole_theta must be within [0, 90 deg]";
  if (o.doublets.neighbours < 1 || !(o.doublets.min_distance >= 0 && o.doublets.max_distance > o.doublets.min_distance))
    return "doublets need neighbours >= 1 and 0 <= min_distance < max_distance";
  return "";
}

DoubletDescriptor doublet_descriptor(double alpha1, double alpha2, double beta1, double beta2) {
  return {float(alpha1), float(alpha2), float(std::cos(beta1)), float(std::sin(beta1)), float(std::cos(beta2)),
          float(std::sin(beta2))};
}

std::vector<PoseVoteMode> cluster_tensor_votes(const std::vector<PoseVote>& votes, const TensorEstimatorOptions& o,
                                               std::size_t max_modes) {
  std::vector<PoseVoteMode> out;
  if (votes.empty()) return out;
  const PoseVoteBandwidths& b = o.bandwidths;
  cluster::MeanShiftOptions ms;
  ms.min_votes = std::max<std::size_t>(1, o.min_votes);
  ms.max_modes = max_modes;
  const cluster::MeanShift shift({{"theta", b.direction},
                                  {"phi", o.phi_bandwidth},
                                  {"alpha + phi cos theta", b.alpha, 2 * kPi},
                                  {"u", b.position},
                                  {"v", b.position},
                                  {"log_scale", b.log_scale}},
                                 ms);
  Eigen::MatrixXd points(Eigen::Index(votes.size()), 6);
  Eigen::VectorXd weights(Eigen::Index(votes.size()));
  for (std::size_t i = 0; i < votes.size(); ++i) {
    const PoseVote& v = votes[i];
    const Eigen::Index row = Eigen::Index(i);
    points(row, 0) = v.theta;
    points(row, 1) = v.phi;
    points(row, 2) = cluster::wrap(v.alpha + v.phi * std::cos(v.theta), 2 * kPi);
    points(row, 3) = v.u;
    points(row, 4) = v.v;
    points(row, 5) = v.log_scale;
    weights(row) = v.weight;
  }
  for (const cluster::Mode& m : shift.cluster(points, weights)) {
    PoseVoteMode mode = pose_vote_mode(m, m.position(0), m.position(1), votes);
    out.push_back(std::move(mode));
  }
  return out;
}

TensorEstimator::TensorEstimator(std::string object, TensorEstimatorOptions options) : object_(std::move(object)) {
  set_options(options);
}

void TensorEstimator::set_options(const TensorEstimatorOptions& options) {
  if (const std::string why = check_tensor_options(options); !why.empty()) throw KnowledgeError("tensor: " + why);
  if (!views_.empty()) {
    TensorEstimatorOptions kept = options;
    kept.features = options_.features;
    kept.doublets = options_.doublets;
    kept.max_features = options_.max_features;
    kept.patches.size = options_.patches.size;
    kept.patches.step = options_.patches.step;
    kept.patches.blur = options_.patches.blur;
    knowledge::DatabaseWriter a, b;
    write_options(a, kept);
    write_options(b, options);
    if (a.bytes() != b.bytes())
      throw KnowledgeError("tensor: the database was trained with other feature or doublet options");
  }
  options_ = options;
}

void TensorEstimator::train(const std::vector<knowledge::LabelledView>& views) {
  for (const knowledge::LabelledView& v : views) {
    View view;
    view.id = v.id;
    view.cMo = v.cMo;
    view.vote = {v.label, v.cMo.translation.z(), v.camera.fx()};
    view.reference = v.camera.project(v.cMo.translation);
    // A view without doublets (too small, edge-on) is kept: it votes for nothing.
    const std::uint32_t index = std::uint32_t(views_.size());
    views_.push_back(view);
    const cv::Mat grey = knowledge::grey_image(v.image, kName);
    views_.back().patch =
        sample_patch(blurred_patch_source(grey, options_.patches.blur), view.reference, 0.0, 1.0, options_.patches);
    for (double factor : training_scales(options_)) {
      cv::Mat scaled = grey;
      if (factor != 1.0) cv::resize(grey, scaled, cv::Size(), factor, factor, cv::INTER_AREA);
      // Positions back in the view's own pixels: the doublets of the view seen
      // at another size, its reference point unchanged.
      for (const features::TensorDoublet& d : image_doublets(scaled, options_))
        prototypes_.push_back({index, float(d.alpha1), float(d.alpha2), float(d.beta1), float(d.beta2),
                               float(d.first_position.x / factor), float(d.first_position.y / factor),
                               float(d.second_position.x / factor), float(d.second_position.y / factor)});
    }
  }
  build_index();
}

void TensorEstimator::build_index() {
  std::vector<float> points;
  points.reserve(prototypes_.size() * 12);
  for (const Prototype& p : prototypes_) {
    for (const DoubletDescriptor& d :
         {doublet_descriptor(p.alpha1, p.alpha2, p.beta1, p.beta2), doublet_descriptor(p.alpha2, p.alpha1, p.beta2, p.beta1)})
      points.insert(points.end(), d.begin(), d.end());
  }
  index_ = KdTree(std::move(points), 6);
  vote_views_.clear();
  std::vector<PatchView> patch_views;
  for (const View& v : views_) {
    vote_views_.push_back(v.vote);
    patch_views.push_back({v.vote.label, v.cMo, v.patch});
  }
  appearances_ = view_appearances(patch_views, options_.patches);
  std::vector<std::vector<double>> distances(views_.size());
  for (const Prototype& p : prototypes_) {
    const cv::Point2d reference = views_[p.view].reference;
    distances[p.view].push_back(std::hypot(p.x1 - reference.x, p.y1 - reference.y));
    distances[p.view].push_back(std::hypot(p.x2 - reference.x, p.y2 - reference.y));
  }
  object_radius_ = object_image_radius(distances);
}

void TensorEstimator::save(const std::filesystem::path& file) const {
  knowledge::DatabaseWriter w;
  w.text(object_);
  write_options(w, options_);
  w.u64(views_.size());
  for (const View& v : views_) {
    w.u64(v.id);
    const knowledge::ViewLabel& l = v.vote.label;
    for (double x : {l.theta, l.phi, l.roll, l.distance}) w.f64(x);
    for (double x : v.cMo.to_array()) w.f64(x);
    for (double x : {v.vote.depth, v.vote.focal, v.reference.x, v.reference.y}) w.f64(x);
    w.matrix(v.patch);
  }
  cv::Mat table(int(prototypes_.size()), 9, CV_32F);
  for (std::size_t i = 0; i < prototypes_.size(); ++i) {
    const Prototype& p = prototypes_[i];
    float* row = table.ptr<float>(int(i));
    const float values[9] = {float(p.view), p.alpha1, p.alpha2, p.beta1, p.beta2, p.x1, p.y1, p.x2, p.y2};
    std::copy(values, values + 9, row);
  }
  w.u64(prototypes_.size());
  if (!prototypes_.empty()) w.matrix(table);
  knowledge::write_database(file, kName, kVersion, w);
}

void TensorEstimator::load(const std::filesystem::path& file) {
  knowledge::DatabaseReader r = knowledge::read_database(file, kName, kVersion);
  const std::string object = r.text();
  if (object != object_) r.fail("was trained on '" + object + "', not '" + object_ + "'");
  const TensorEstimatorOptions options = read_options(r);
  if (const std::string why = check_tensor_options(options); !why.empty()) r.fail("holds impossible options: " + why);
  const std::uint64_t view_count = r.u64();
  if (view_count > 10'000'000) r.fail("holds an impossible view count (corrupt)");
  std::vector<View> views;
  for (std::uint64_t i = 0; i < view_count; ++i) {
    View v;
    v.id = r.u64();
    v.vote.label.theta = r.f64();
    v.vote.label.phi = r.f64();
    v.vote.label.roll = r.f64();
    v.vote.label.distance = r.f64();
    std::array<double, 6> pose;
    for (double& x : pose) x = r.f64();
    v.cMo = Pose::from_array(pose);
    v.vote.depth = r.f64();
    v.vote.focal = r.f64();
    if (!(v.vote.depth > 0 && v.vote.focal > 0)) r.fail("view " + std::to_string(v.id) + " has no depth or focal length (corrupt)");
    v.reference.x = r.f64();
    v.reference.y = r.f64();
    v.patch = r.matrix();
    const int side = options.patches.size;
    if (v.patch.type() != CV_32F || v.patch.rows != side || v.patch.cols != side)
      r.fail("view " + std::to_string(v.id) + " has a patch of another shape (corrupt)");
    if (!cv::checkRange(v.patch)) r.fail("view " + std::to_string(v.id) + " has a non-finite patch (corrupt)");
    views.push_back(v);
  }
  const std::uint64_t count = r.u64();
  std::vector<Prototype> prototypes;
  if (count > 0) {
    const cv::Mat table = r.matrix();
    if (table.type() != CV_32F || table.cols != 9 || std::uint64_t(table.rows) != count)
      r.fail("has a prototype table of another shape (corrupt)");
    prototypes.reserve(count);
    for (int i = 0; i < table.rows; ++i) {
      const float* row = table.ptr<float>(i);
      for (int k = 0; k < 9; ++k)
        if (!std::isfinite(row[k])) r.fail("prototype " + std::to_string(i) + " holds a non-finite value");
      if (row[0] < 0 || row[0] >= float(views.size()) || row[0] != std::floor(row[0]))
        r.fail("prototype " + std::to_string(i) + " names no view (corrupt)");
      prototypes.push_back({std::uint32_t(row[0]), row[1], row[2], row[3], row[4], row[5], row[6], row[7], row[8]});
    }
  }
  if (!r.at_end()) r.fail("has data after its last prototype (corrupt)");
  options_ = options;
  views_ = std::move(views);
  prototypes_ = std::move(prototypes);
  build_index();
}

std::vector<PoseVote> TensorEstimator::votes(const cv::Mat& image) const {
  std::vector<PoseVote> out;
  if (prototypes_.empty()) return out;
  const cv::Mat grey = knowledge::grey_image(image, kName);
  const features::TensorDoublets doublets = image_doublets(grey, options_);
  const double min_log = std::log(options_.min_scale), max_log = std::log(options_.max_scale);
  const double max_distance2 = options_.max_match_distance * options_.max_match_distance;
  // The doublets matched in parallel (oneTBB), their votes joined in the
  // doublets' order: the same votes as one after another.
  std::vector<std::vector<PoseVote>> votes_of(doublets.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, doublets.size()),
                    [&](const tbb::blocked_range<std::size_t>& range) {
      std::vector<std::pair<std::size_t, float>> matches;
      for (std::size_t k = range.begin(); k != range.end(); ++k) {
        std::vector<PoseVote>& out = votes_of[k];
        const features::TensorDoublet& d = doublets[k];
        const DoubletDescriptor descriptor = doublet_descriptor(d);
        index_.nearest(descriptor.data(), std::size_t(options_.matches), float(options_.max_match_distance), matches);
        for (const auto& [row, distance2] : matches) {
          const Prototype& p = prototypes_[row / 2];
          const bool swapped = row % 2 == 1;
          const cv::Point2d a(p.x1, p.y1), b(p.x2, p.y2);
          const Similarity2D similarity =
              similarity_from_pairs(swapped ? b : a, swapped ? a : b, d.first_position, d.second_position);
          if (!(similarity.scale > 0)) continue;
          const double log_scale = std::log(similarity.scale);
          if (log_scale < min_log || log_scale > max_log) continue;
          if (std::abs(similarity.angle) > options_.max_alpha) continue;
          const View& view = views_[p.view];
          const cv::Point2d reference = similarity.apply(view.reference);
          // The reference point may lie a little outside the image (an object at
          // the border), not far.
          if (reference.x < -0.25 * grey.cols || reference.x > 1.25 * grey.cols || reference.y < -0.25 * grey.rows ||
              reference.y > 1.25 * grey.rows)
            continue;
          PoseVote vote;
          vote.theta = view.vote.label.theta;
          vote.phi = view.vote.label.phi;
          vote.alpha = similarity.angle;
          vote.u = reference.x;
          vote.v = reference.y;
          vote.log_scale = log_scale;
          vote.view = p.view;
          vote.feature = k;
          vote.weight = options_.weigh_matches ? 1.0 - double(distance2) / max_distance2 : 1.0;
          if (!(vote.weight > 0)) continue;
          out.push_back(vote);
        }
      }
                    });
  for (const std::vector<PoseVote>& v : votes_of) out.insert(out.end(), v.begin(), v.end());
  return out;
}

PoseVoteMode TensorEstimator::refine(const PoseVoteMode& mode, const cv::Mat& image, const CameraModel& camera,
                                     bool more_starts) const {
  const knowledge::ViewLabel& dominant = views_.at(mode.dominant_view).vote.label;
  // alpha + phi cos theta is what the votes of neighbouring views agree on
  // (cluster_tensor_votes); alpha against a view follows from it.
  double consistent = mode.alpha + mode.phi * std::cos(mode.theta);
  // The view to refine around: near the mode and, among those, one with
  // neighbours on both sides of both axes (the query then lies between views
  // the model passes through, not beyond the last), off the pole.
  auto centre_view = [&](double theta, double phi) {
    std::vector<std::pair<double, std::size_t>> near;  // (angle to the mode, view)
    for (std::size_t k = 0; k < views_.size(); ++k) {
      const knowledge::ViewLabel& l = views_[k].vote.label;
      if (std::abs(l.roll - dominant.roll) > 1e-6 || std::abs(l.distance - dominant.distance) > 1e-6) continue;
      if (appearances_[k].d_theta.empty() && appearances_[k].d_phi.empty()) continue;
      const double c = std::cos(theta) * std::cos(l.theta) + std::sin(theta) * std::sin(l.theta) * std::cos(phi - l.phi);
      near.push_back({std::acos(std::clamp(c, -1.0, 1.0)), k});
    }
    if (near.empty()) return views_.size();
    std::sort(near.begin(), near.end());
    const ViewAppearance& first = appearances_[near.front().second];
    const double reach = near.front().first + 0.75 * std::max(first.theta_step, first.phi_step);
    auto quality = [&](std::size_t k) {
      const ViewAppearance& a = appearances_[k];
      return 2 * int(!a.d_phi.empty()) + int(!a.d2_theta.empty()) + int(!a.d2_phi.empty());
    };
    std::size_t best = near.front().second;
    for (const auto& [angle, k] : near)
      if (angle <= reach && quality(k) > quality(best)) best = k;
    return best;
  };
  // The rotation of a view's camera seen at the image centre (as mode_hypothesis
  // composes it), for the in-plane turn between views.
  auto view_pose = [&](const knowledge::ViewLabel& label, std::size_t like) {
    return object_in_camera(label, 0.0, camera.cx(), camera.cy(), 1.0, camera, views_[like].vote);
  };
  const std::size_t first = centre_view(mode.theta, mode.phi);
  PoseVoteMode out = mode;
  if (first >= views_.size()) return out;
  // The query blurred like the training patches, relative to the object's size.
  const ViewPatchOptions& po = options_.patches;
  const cv::Mat source = blurred_around(image, {mode.u, mode.v},
                                        mode.scale * 0.75 * po.size * po.step + 4 * po.blur * mode.scale + 16,
                                        po.blur * mode.scale);
  // Starts: the centre view and the views of its row refine_phi_starts phi
  // steps either side; near the pole the votes trade phi against alpha, and
  // the appearance (the foreshortening) decides between the starts.
  std::vector<std::size_t> starts{first};
  const knowledge::ViewLabel& centre = views_[first].vote.label;
  const double phi_step = appearances_[first].phi_step;
  for (int k = 1; more_starts && phi_step > 0 && mode.theta < options_.pole_theta && k <= options_.refine_phi_starts; ++k)
    for (int side : {-1, 1})
      for (std::size_t m = 0; m < views_.size(); ++m) {
        const knowledge::ViewLabel& l = views_[m].vote.label;
        if (std::abs(l.roll - centre.roll) < 1e-6 && std::abs(l.distance - centre.distance) < 1e-6 &&
            std::abs(l.theta - centre.theta) < 1e-6 &&
            std::abs(std::remainder(l.phi - centre.phi - side * k * phi_step, 2 * kPi)) < 1e-3)
          starts.push_back(m);
      }
  if (more_starts && phi_step > 0 && mode.theta < options_.pole_theta) {
    // Near the pole the mode may lie far along phi + alpha = const: the views
    // of the centre's row are screened by their plain correlation with the
    // query at the mode's alignment, and the best two not yet among the starts
    // become starts too.
    std::vector<std::pair<double, std::size_t>> screened;
    for (std::size_t m = 0; m < views_.size(); ++m) {
      const knowledge::ViewLabel& l = views_[m].vote.label;
      if (std::abs(l.roll - centre.roll) > 1e-6 || std::abs(l.distance - centre.distance) > 1e-6 ||
          std::abs(l.theta - centre.theta) > 1e-6 || std::find(starts.begin(), starts.end(), m) != starts.end())
        continue;
      screened.push_back({0.0, m});
    }
    tbb::parallel_for(std::size_t(0), screened.size(), [&](std::size_t k) {
      const knowledge::ViewLabel& l = views_[screened[k].second].vote.label;
      const PatchAlignment at{mode.u, mode.v, std::remainder(consistent - l.phi * std::cos(l.theta), 2 * kPi), mode.scale};
      screened[k].first = -patch_correlation(source, appearances_[screened[k].second], at, options_.patches);
    });
    std::sort(screened.begin(), screened.end());
    for (std::size_t k = 0; k < std::min<std::size_t>(2, screened.size()); ++k) starts.push_back(screened[k].second);
  }
  // The starts refined in parallel (oneTBB), the best taken in their order:
  // the same result as one after another.
  std::vector<std::pair<PoseVoteMode, double>> refined(starts.size(), {mode, -2.0});
  tbb::parallel_for(std::size_t(0), starts.size(), [&](std::size_t s) {
    std::size_t view = starts[s];
    PoseVoteMode& candidate = refined[s].first;
    double& correlation = refined[s].second;
    const knowledge::ViewLabel& start = views_[view].vote.label;
    PatchAlignment alignment{mode.u, mode.v, std::remainder(consistent - start.phi * std::cos(start.theta), 2 * kPi),
                             mode.scale};
    // A second round from the view nearest the first round's result.
    for (int round = 0; round < 2; ++round) {
      const knowledge::ViewLabel& l = views_[view].vote.label;
      const ViewInterpolation r = interpolate_view(source, appearances_[view], alignment, options_.patches);
      if (!r.accepted) break;
      double theta = l.theta + r.d_theta, phi = l.phi + r.d_phi;
      if (theta < 0) theta = -theta, phi += kPi;  // across the pole
      alignment = r.alignment;
      correlation = r.correlation;
      knowledge::ViewLabel refined = l;
      refined.theta = theta;
      refined.phi = std::remainder(phi, 2 * kPi);
      const Pose centre_pose = view_pose(l, view);
      candidate.theta = refined.theta;
      candidate.phi = refined.phi;
      // The query is the centre view turned by alpha; the refined view is
      // turned into the centre view by their twist.
      candidate.alpha = std::remainder(alignment.alpha + view_twist(centre_pose, view_pose(refined, view)), 2 * kPi);
      candidate.u = alignment.u;
      candidate.v = alignment.v;
      candidate.scale = alignment.scale;
      candidate.dominant_view = view;
      const std::size_t next = centre_view(theta, phi);
      if (next == view || next >= views_.size()) break;
      alignment.alpha =
          std::remainder(alignment.alpha + view_twist(centre_pose, view_pose(views_[next].vote.label, next)), 2 * kPi);
      view = next;
    }
  });
  double best_correlation = -2;
  for (const auto& [candidate, correlation] : refined)
    if (correlation > best_correlation) best_correlation = correlation, out = candidate;
  return out;
}

ObjectHypotheses TensorEstimator::estimate(const cv::Mat& image, const CameraModel& camera, std::size_t count) const {
  ObjectHypotheses out;
  if (views_.empty() || count == 0) return out;
  cv::Mat grey;
  if (options_.refine_views) grey = blurred_patch_source(knowledge::grey_image(image, kName), 0.0);
  auto confidence = [this](const PoseVoteMode& mode) { return mode.support / (mode.support + options_.half_confidence_votes); };
  if (!rank_by_location_) {
    // More modes than hypotheses: some fall to min_separation.
    const std::size_t modes = options_.min_separation > 0 ? 8 * count : count;
    for (PoseVoteMode mode : cluster_tensor_votes(votes(image), options_, modes)) {
      if (out.ranked.size() == count) break;
      const bool apart = std::all_of(out.ranked.begin(), out.ranked.end(), [&](const ObjectHypothesis& h) {
        return std::hypot(h.u - mode.u, h.v - mode.v) >= options_.min_separation;
      });
      if (!apart) continue;
      if (options_.refine_views) mode = refine(mode, grey, camera, out.ranked.empty());
      out.ranked.push_back(mode_hypothesis(mode, vote_views_, camera, object_, kName, confidence(mode)));
    }
    return out;
  }
  // Eight modes a hypothesis, ranked by location (location_ranking.hpp): with
  // several objects in the image, each one's best mode before any second mode
  // of one of them; only the modes that become hypotheses are refined.
  const double radius = options_.min_separation > 0 ? std::max(options_.min_separation, object_radius_) : 0.0;
  const std::vector<PoseVoteMode> modes = cluster_tensor_votes(votes(image), options_, 8 * count);
  std::vector<ObjectHypothesis> places(modes.size());
  for (std::size_t i = 0; i < modes.size(); ++i) {
    places[i].u = modes[i].u, places[i].v = modes[i].v, places[i].scale = modes[i].scale;
    places[i].confidence = confidence(modes[i]);
  }
  const std::vector<std::size_t> order = location_order(places, radius);
  for (std::size_t k = 0; k < std::min(count, order.size()); ++k) {
    PoseVoteMode mode = modes[order[k]];
    if (options_.refine_views) mode = refine(mode, grey, camera, k == 0);
    out.ranked.push_back(mode_hypothesis(mode, vote_views_, camera, object_, kName, places[order[k]].confidence));
  }
  return out;
}

}  // namespace visatec::pose
