#include "visatec/pose/two_d_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <tuple>

#include "visatec/features/cartesian_invariants.hpp"
#include "visatec/features/point_feature_input.hpp"
#include "visatec/knowledge/database_file.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/pose/similarity_2d.hpp"
#include "estimator_database.hpp"

namespace visatec::pose {

namespace {

using knowledge::KnowledgeError;
constexpr double kPi = 3.14159265358979323846;

void check_options(const TwoDEstimatorOptions& o) {
  auto fail = [](const std::string& why) { throw KnowledgeError(std::string("two_d: ") + why); };
  if (o.sigmas.empty() || o.sigmas.size() > 8) fail("needs 1..8 invariant scales");
  for (double s : o.sigmas)
    if (!(s > 0.1 && s < 50)) fail("invariant scales must be within 0.1..50 pixels");
  if (o.neighbours < 1 || o.neighbours > 20) fail("neighbours must be within 1..20");
  if (!(o.alpha_bandwidth > 0 && o.alpha_bandwidth < 0.5) || !(o.position_bandwidth > 0) || !(o.inlier_distance > 0))
    fail("bandwidths and the inlier distance must be positive (alpha below 0.5 rad)");
  if (o.min_votes < 1) fail("min_votes must be at least 1");
  if (!(o.multivector.coarse_scale > o.multivector.fine_scale) || !(o.multivector.fine_scale > 0))
    fail("the structure multivector needs 0 < fine_scale < coarse_scale");
}

cv::Mat to_grey(const cv::Mat& image) {
  try {
    return features::to_grey_double(image, "two_d");
  } catch (const std::invalid_argument& e) {
    throw KnowledgeError(e.what());
  }
}

// The view order of the default choice: nearest theta = 0 first.
auto view_rank(const knowledge::LabelledView& v) { return std::make_tuple(v.label.theta, v.label.phi, v.id); }

}  // namespace

TwoDFeatures two_d_features(const cv::Mat& grey, const TwoDEstimatorOptions& o) {
  TwoDFeatures out;
  const Keypoints keypoints = features::harris_corners(grey, o.harris);
  // The multivector (image-sized DFTs) only over the points' bounding box and
  // a margin of real image around it, beyond which the Poisson kernels'
  // weight is negligible: on a dark background that is the object alone.
  cv::Rect box;
  for (const Keypoint& k : keypoints) {
    const cv::Rect pixel(int(std::floor(k.position.x)), int(std::floor(k.position.y)), 2, 2);
    box = box.area() == 0 ? pixel : (box | pixel);
  }
  const int margin = int(std::ceil(12.0 * o.multivector.coarse_scale));
  box = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
        cv::Rect(0, 0, grey.cols, grey.rows);
  const features::StructureMultivectorFields fields =
      keypoints.empty() ? features::StructureMultivectorFields{}
                        : features::structure_multivector(grey(box), o.multivector);
  const int per_scale = 7;
  out.descriptors.resize(Eigen::Index(keypoints.size()), Eigen::Index(per_scale * o.sigmas.size() + 3));
  for (std::size_t n = 0; n < keypoints.size(); ++n) {
    const cv::Point2d p = keypoints[n].position;
    const Eigen::Index row = Eigen::Index(n);
    Eigen::Index column = 0;
    for (std::size_t k = 0; k < o.sigmas.size(); ++k) {
      const features::GaussianJet jet = features::gaussian_jet(grey, p, o.sigmas[k]);
      const features::CartesianInvariants ir = features::cartesian_invariants(jet);
      // Gauge form: IR3..IR5 = (Lvv, -Lvw, Lww) Lw^2, IR6..IR9 = (...) Lw^3.
      const double lw = std::sqrt(std::max(ir[1], 0.0)) + 1e-12;
      for (int i = 2; i < 5; ++i) out.descriptors(row, column++) = std::atan(ir[std::size_t(i)] / (lw * lw * lw));
      for (int i = 5; i < 9; ++i)
        out.descriptors(row, column++) = std::atan(ir[std::size_t(i)] / (lw * lw * lw * lw));
      if (k + 1 == o.sigmas.size()) out.directions.push_back(std::atan2(jet.ly, jet.lx));
    }
    const int x = std::clamp(int(std::lround(p.x)) - box.x, 0, box.width - 1);
    const int y = std::clamp(int(std::lround(p.y)) - box.y, 0, box.height - 1);
    const double major = fields.major_amplitude.at<double>(y, x), minor = fields.minor_amplitude.at<double>(y, x);
    const double phase = fields.major_phase.at<double>(y, x);
    out.descriptors(row, column++) = minor / (major + minor + 1e-12);
    out.descriptors(row, column++) = std::cos(phase);
    out.descriptors(row, column++) = std::abs(std::sin(phase));
    out.positions.push_back(p);
  }
  return out;
}

TwoDEstimator::TwoDEstimator(std::string object, TwoDEstimatorOptions options)
    : object_(std::move(object)), options_(std::move(options)) {
  check_options(options_);
}

void TwoDEstimator::train(const std::vector<knowledge::LabelledView>& views) {
  const knowledge::LabelledView* chosen = nullptr;
  for (const knowledge::LabelledView& v : views) {
    if (v.optimal && !options_.view_id) {  // the base's optimal view wins (seed 6.2: trained there)
      chosen = &v;
      break;
    }
    if (options_.view_id) {
      if (v.id == *options_.view_id) chosen = &v;
      continue;
    }
    if (trained_ && !(view_rank(v) < std::make_tuple(view_.label.theta, view_.label.phi, view_id_))) continue;
    if (!chosen || view_rank(v) < view_rank(*chosen)) chosen = &v;
  }
  if (!chosen) return;  // nothing nearer the pole (or not the wanted view)
  // A view with fewer than min_votes points trains, and then finds nothing.
  features_ = two_d_features(to_grey(chosen->image), options_);
  view_id_ = chosen->id;
  view_.label = chosen->label;
  view_.depth = chosen->cMo.translation.z();
  view_.focal = chosen->camera.fx();
  reference_ = chosen->camera.project(chosen->cMo.translation);
  trained_ = true;
}

void TwoDEstimator::save(const std::filesystem::path& file) const {
  knowledge::DatabaseWriter w;
  const TwoDEstimatorOptions& o = options_;
  w.text(object_);
  write_harris_options(w, o.harris);
  w.u32(std::uint32_t(o.sigmas.size()));
  for (double s : o.sigmas) w.f64(s);
  const auto& m = o.multivector;
  for (double x : {m.fine_scale, m.coarse_scale, m.orientation_sigma, m.threshold, m.energy_sigma}) w.f64(x);
  for (double x : {o.alpha_bandwidth, o.position_bandwidth, o.inlier_distance}) w.f64(x);
  w.u32(std::uint32_t(o.neighbours));
  w.u32(std::uint32_t(o.min_votes));
  w.u32(o.view_id ? 1 : 0);
  w.u64(o.view_id.value_or(0));
  w.u32(trained_ ? 1 : 0);
  w.u64(view_id_);
  write_view_label(w, view_.label);
  for (double x : {view_.depth, view_.focal, reference_.x, reference_.y}) w.f64(x);
  w.u64(features_.positions.size());
  w.u32(std::uint32_t(features_.descriptors.cols()));
  for (std::size_t i = 0; i < features_.positions.size(); ++i) {
    w.f64(features_.positions[i].x);
    w.f64(features_.positions[i].y);
    w.f64(features_.directions[i]);
    for (Eigen::Index c = 0; c < features_.descriptors.cols(); ++c) w.f64(features_.descriptors(Eigen::Index(i), c));
  }
  knowledge::write_database(file, kName, kVersion, w);
}

void TwoDEstimator::load(const std::filesystem::path& file) {
  knowledge::DatabaseReader r = knowledge::read_database(file, kName, kVersion);
  const std::string object = r.text();
  if (object != object_) r.fail("was trained on '" + object + "', not '" + object_ + "'");
  TwoDEstimatorOptions o;
  o.harris = read_harris_options(r);
  const std::uint32_t scales = r.u32();
  if (scales > 8) r.fail("holds " + std::to_string(scales) + " invariant scales (corrupt)");
  o.sigmas.assign(scales, 0.0);
  for (double& s : o.sigmas) s = r.f64();
  auto& m = o.multivector;
  m.fine_scale = r.f64();
  m.coarse_scale = r.f64();
  m.orientation_sigma = r.f64();
  m.threshold = r.f64();
  m.energy_sigma = r.f64();
  DatabaseOptionsCheck<features::StructureMultivectorOptions> multivector_check(m, r);
  features::StructureMultivectorOptions::describe(multivector_check);
  o.alpha_bandwidth = r.f64();
  o.position_bandwidth = r.f64();
  o.inlier_distance = r.f64();
  o.neighbours = int(r.u32());
  o.min_votes = int(r.u32());
  const bool has_view = r.u32() != 0;
  const std::uint64_t wanted = r.u64();
  if (has_view) o.view_id = std::size_t(wanted);
  try {
    check_options(o);
  } catch (const KnowledgeError& e) {
    r.fail(std::string("holds impossible options (") + e.what() + ")");
  }
  const bool trained = r.u32() != 0;
  const std::uint64_t view_id = r.u64();
  VoteView view;
  view.label = read_view_label(r);
  view.depth = r.f64();
  view.focal = r.f64();
  cv::Point2d reference;
  reference.x = r.f64();
  reference.y = r.f64();
  const std::uint64_t count = r.u64();
  const std::uint32_t columns = r.u32();
  if (count > 1000000 || columns != 7 * o.sigmas.size() + 3) r.fail("holds a point table of the wrong size (corrupt)");
  TwoDFeatures features;
  features.descriptors.resize(Eigen::Index(count), Eigen::Index(columns));
  for (std::uint64_t i = 0; i < count; ++i) {
    cv::Point2d p;
    p.x = r.f64();
    p.y = r.f64();
    features.positions.push_back(p);
    features.directions.push_back(r.f64());
    for (Eigen::Index c = 0; c < Eigen::Index(columns); ++c) features.descriptors(Eigen::Index(i), c) = r.f64();
  }
  if (!r.at_end()) r.fail("has data after its last point (corrupt)");
  options_ = std::move(o);
  trained_ = trained;
  view_id_ = std::size_t(view_id);
  view_ = view;
  reference_ = reference;
  features_ = std::move(features);
}

ObjectHypotheses TwoDEstimator::estimate(const cv::Mat& image, const CameraModel& camera, std::size_t count) const {
  ObjectHypotheses out;
  if (!trained_ || count == 0 || features_.positions.size() < std::size_t(options_.min_votes)) return out;
  const TwoDFeatures query = two_d_features(to_grey(image), options_);
  const std::size_t trained_points = features_.positions.size();
  if (query.positions.empty()) return out;

  // Matches: each query point with its nearest trained points.
  struct Match {
    std::size_t query, trained;
  };
  std::vector<Match> matches;
  std::vector<PoseVote> votes;
  const std::size_t k = std::min<std::size_t>(std::size_t(options_.neighbours), trained_points);
  std::vector<std::size_t> order(trained_points);
  std::vector<double> distance(trained_points);
  for (std::size_t i = 0; i < query.positions.size(); ++i) {
    for (std::size_t j = 0; j < trained_points; ++j)
      distance[j] = (features_.descriptors.row(Eigen::Index(j)) - query.descriptors.row(Eigen::Index(i))).squaredNorm();
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(k), order.end(), [&distance](std::size_t a, std::size_t b) {
      return distance[a] < distance[b] || (distance[a] == distance[b] && a < b);
    });
    for (std::size_t m = 0; m < k; ++m) {
      const std::size_t j = order[m];
      const double alpha = std::remainder(query.directions[i] - features_.directions[j], 2 * kPi);
      const double c = std::cos(alpha), s = std::sin(alpha);
      const cv::Point2d offset = reference_ - features_.positions[j];
      PoseVote vote;
      vote.theta = view_.label.theta;
      vote.phi = view_.label.phi;
      vote.alpha = alpha;
      vote.u = query.positions[i].x + c * offset.x - s * offset.y;
      vote.v = query.positions[i].y + s * offset.x + c * offset.y;
      vote.weight = 1.0 / (1.0 + distance[j]);
      vote.feature = i;
      votes.push_back(vote);
      matches.push_back({i, j});
    }
  }
  PoseVoteBandwidths bandwidths;
  bandwidths.alpha = options_.alpha_bandwidth;
  bandwidths.position = options_.position_bandwidth;
  const std::vector<VoteView> views{view_};
  std::vector<std::pair<double, cv::Point2d>> found;  // alpha, position of the hypotheses so far
  for (const PoseVoteMode& mode : cluster_pose_votes(votes, bandwidths, 4 * count, std::size_t(options_.min_votes))) {
    // The rigid fit of the mode's pairs, then twice over every match within inlier_distance.
    std::vector<std::pair<cv::Point2d, cv::Point2d>> pairs;
    for (std::size_t v : mode.votes)
      pairs.emplace_back(features_.positions[matches[v].trained], query.positions[matches[v].query]);
    double rms = 0;
    Similarity2D fit = fit_similarity(pairs, false, &rms);
    std::size_t inliers = 0;
    for (int round = 0; round < 2; ++round) {
      pairs.clear();
      std::set<std::size_t> used_query, used_trained;
      for (const Match& m : matches) {
        const cv::Point2d p = features_.positions[m.trained], q = query.positions[m.query];
        const cv::Point2d r = q - fit.apply(p);
        if (std::hypot(r.x, r.y) > options_.inlier_distance) continue;
        if (used_query.count(m.query) || used_trained.count(m.trained)) continue;
        used_query.insert(m.query);
        used_trained.insert(m.trained);
        pairs.emplace_back(p, q);
      }
      if (pairs.size() < 2) break;
      fit = fit_similarity(pairs, false, &rms);
      inliers = pairs.size();
    }
    if (inliers < std::size_t(options_.min_votes)) continue;
    const cv::Point2d position = fit.apply(reference_);
    bool duplicate = false;
    for (const auto& [a, p] : found)
      duplicate = duplicate || (std::abs(std::remainder(a - fit.angle, 2 * kPi)) < options_.alpha_bandwidth &&
                                cv::norm(p - position) < options_.position_bandwidth);
    if (duplicate) continue;
    found.emplace_back(fit.angle, position);
    PoseVoteMode refined = mode;
    refined.theta = view_.label.theta;
    refined.phi = view_.label.phi;
    refined.alpha = fit.angle;
    refined.u = position.x;
    refined.v = position.y;
    refined.scale = 1.0;
    refined.dominant_view = 0;
    const double share = std::min(1.0, double(inliers) / double(trained_points));
    const double quality = std::exp(-std::pow(rms / options_.inlier_distance, 2));
    out.ranked.push_back(mode_hypothesis(refined, views, camera, object_, kName, share * quality));
    if (out.ranked.size() == count) break;
  }
  out.rank();
  return out;
}

}  // namespace visatec::pose
