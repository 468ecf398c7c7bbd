#include "visatec/pose/log_polar_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include <opencv2/core.hpp>

#include "visatec/features/point_feature_input.hpp"
#include "visatec/knowledge/database_file.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/pose/location_ranking.hpp"
#include "visatec/pose/similarity_2d.hpp"
#include "estimator_database.hpp"

namespace visatec::pose {

namespace {

using knowledge::KnowledgeError;

void check_options(const LogPolarEstimatorOptions& o) {
  auto fail = [](const std::string& why) { throw KnowledgeError(std::string("log_polar: ") + why); };
  if (o.grid.radial_samples < 4 || o.grid.radial_samples > 256 || o.grid.angular_samples < 8 ||
      o.grid.angular_samples > 256)
    fail("the log-polar grid must have 4..256 radial and 8..256 angular samples");
  if (!(o.grid.min_radius > 0) || !(o.grid.max_radius > o.grid.min_radius)) fail("need 0 < min_radius < max_radius");
  if (o.radial_frequencies < 1 || o.radial_frequencies > o.grid.radial_samples / 2 + 1)
    fail("radial_frequencies must be within 1..radial_samples/2+1");
  // Not 2 * angular_frequencies - 1 > angular_samples: a database's count could overflow it.
  if (o.angular_frequencies < 1 || o.angular_frequencies > (o.grid.angular_samples + 1) / 2)
    fail("angular_frequencies must be within 1..(angular_samples+1)/2");
  if (o.radial_frequencies * (2 * o.angular_frequencies - 1) < 3) fail("the descriptor needs at least 3 frequencies");
  if (o.neighbours < 1 || o.neighbours > 100) fail("neighbours must be within 1..100");
  if (o.min_votes < 1) fail("min_votes must be at least 1");
  if (!(o.view_power >= 0 && o.view_power <= 10)) fail("view_power must be within 0..10");
  if (!(o.inlier_distance > 0)) fail("inlier_distance must be positive");
}

cv::Mat to_grey(const cv::Mat& image) {
  try {
    return features::to_grey_double(image, "log_polar");
  } catch (const std::invalid_argument& e) {
    throw KnowledgeError(e.what());
  }
}

}  // namespace

features::LogPolarPatch log_polar_patch_from_samples(const cv::Mat& samples) {
  features::LogPolarPatch patch;
  samples.convertTo(patch.samples, CV_64F);
  // cv::dft shares FFTW's unnormalised forward convention.
  cv::dft(patch.samples, patch.spectrum, cv::DFT_COMPLEX_OUTPUT);
  return patch;
}

Eigen::VectorXf log_polar_descriptor(const cv::Mat& magnitude, const LogPolarEstimatorOptions& o) {
  const int rows = magnitude.rows, cols = magnitude.cols;
  Eigen::VectorXf d(o.radial_frequencies * (2 * o.angular_frequencies - 1) - 1);
  int n = 0;
  for (int i = 0; i < o.radial_frequencies; ++i)
    for (int j = -(o.angular_frequencies - 1); j <= o.angular_frequencies - 1; ++j) {
      if (i == 0 && j == 0) continue;
      d(n++) = float(std::sqrt(magnitude.at<double>(i % rows, (j + cols) % cols)));
    }
  d.array() -= d.mean();
  const float norm = d.norm();
  if (norm > 1e-20f) d /= norm;
  return d;
}

LogPolarEstimator::LogPolarEstimator(std::string object, LogPolarEstimatorOptions options)
    : object_(std::move(object)), options_(options) {
  check_options(options_);
  sampler_ = std::make_unique<features::LogPolarSampler>(options_.grid);
}

LogPolarEstimator::~LogPolarEstimator() = default;

features::LogPolarPatches LogPolarEstimator::query_features(const cv::Mat& image) const {
  const cv::Mat grey = to_grey(image);
  features::LogPolarPatches out;
  out.grid = options_.grid;
  for (const Keypoint& k : features::harris_corners(grey, options_.harris))
    out.patches.push_back(sampler_->sample(grey, k));
  return out;
}

void LogPolarEstimator::train(const std::vector<knowledge::LabelledView>& views) {
  const int dimension = int(log_polar_descriptor(cv::Mat::zeros(options_.grid.radial_samples,
                                                                options_.grid.angular_samples, CV_64F),
                                                 options_).size());
  const int patch_size = options_.grid.radial_samples * options_.grid.angular_samples;
  std::vector<Eigen::VectorXf> descriptors;
  std::vector<cv::Mat> patch_samples;
  std::vector<cv::Point2d> positions;
  std::vector<std::uint32_t> view_of;
  for (const knowledge::LabelledView& v : views) {
    // The views at the pole differ only by an in-plane rotation, which the
    // votes' coordinates absorb (pose_votes.hpp): one of them stands for all,
    // rather than weighing that direction as many times as there are phi.
    const auto at_pole = [&v](const View& w) {
      return w.vote.label.theta < 1e-9 && std::abs(w.vote.label.roll - v.label.roll) < 1e-9 &&
             std::abs(w.vote.label.distance - v.label.distance) < 1e-9;
    };
    if (v.label.theta < 1e-9 && std::any_of(views_.begin(), views_.end(), at_pole)) {
      ++pole_duplicates_;
      continue;
    }
    const features::LogPolarPatches patches = query_features(v.image);
    View view;
    view.id = v.id;
    view.vote.label = v.label;
    view.vote.depth = v.cMo.translation.z();
    view.vote.focal = v.camera.fx();
    view.reference = v.camera.project(v.cMo.translation);
    const std::uint32_t index = std::uint32_t(views_.size());
    for (const auto& p : patches.patches) {
      descriptors.push_back(log_polar_descriptor(p.magnitude, options_));
      patch_samples.push_back(p.samples);
      positions.push_back(p.keypoint.position);
      view_of.push_back(index);
    }
    views_.push_back(view);
  }
  const Eigen::Index old = descriptors_.rows(), added = Eigen::Index(descriptors.size());
  descriptors_.conservativeResize(old + added, dimension);
  samples_.conservativeResize(old + added, patch_size);
  for (Eigen::Index i = 0; i < added; ++i) {
    descriptors_.row(old + i) = descriptors[std::size_t(i)].transpose();
    const cv::Mat& s = patch_samples[std::size_t(i)];
    for (int k = 0; k < patch_size; ++k) samples_(old + i, k) = float(s.at<double>(k / s.cols, k % s.cols));
  }
  positions_.insert(positions_.end(), positions.begin(), positions.end());
  view_of_.insert(view_of_.end(), view_of.begin(), view_of.end());
  measure_object();
}

void LogPolarEstimator::measure_object() {
  std::vector<std::vector<double>> distances(views_.size());
  for (std::size_t i = 0; i < positions_.size(); ++i)
    distances[view_of_[i]].push_back(cv::norm(positions_[i] - views_[view_of_[i]].reference));
  object_radius_ = object_image_radius(distances);
}

void LogPolarEstimator::save(const std::filesystem::path& file) const {
  knowledge::DatabaseWriter w;
  const LogPolarEstimatorOptions& o = options_;
  w.text(object_);
  write_harris_options(w, o.harris);
  w.u32(std::uint32_t(o.grid.radial_samples));
  w.u32(std::uint32_t(o.grid.angular_samples));
  w.f64(o.grid.min_radius);
  w.f64(o.grid.max_radius);
  for (int x : {o.radial_frequencies, o.angular_frequencies, o.neighbours, o.min_votes}) w.u32(std::uint32_t(x));
  w.f64(o.min_correlation);
  w.f64(o.view_power);
  w.f64(o.inlier_distance);
  for (double x : {o.bandwidths.direction, o.bandwidths.alpha, o.bandwidths.position,
                   o.bandwidths.log_scale})
    w.f64(x);
  w.u64(pole_duplicates_);
  w.u64(views_.size());
  for (const View& v : views_) {
    w.u64(v.id);
    write_view_label(w, v.vote.label);
    for (double x : {v.vote.depth, v.vote.focal, v.reference.x, v.reference.y}) w.f64(x);
  }
  w.u64(positions_.size());
  cv::Mat descriptors(int(descriptors_.rows()), int(descriptors_.cols()), CV_32F, const_cast<float*>(descriptors_.data()));
  cv::Mat samples(int(samples_.rows()), int(samples_.cols()), CV_32F, const_cast<float*>(samples_.data()));
  w.matrix(descriptors);
  w.matrix(samples);
  for (std::size_t i = 0; i < positions_.size(); ++i) {
    w.f64(positions_[i].x);
    w.f64(positions_[i].y);
    w.u32(view_of_[i]);
  }
  knowledge::write_database(file, kName, kVersion, w);
}

void LogPolarEstimator::load(const std::filesystem::path& file) {
  knowledge::DatabaseReader r = knowledge::read_database(file, kName, kVersion);
  const std::string object = r.text();
  if (object != object_) r.fail("was trained on '" + object + "', not '" + object_ + "'");
  LogPolarEstimatorOptions o;
  o.harris = read_harris_options(r);
  o.grid.radial_samples = int(r.u32());
  o.grid.angular_samples = int(r.u32());
  o.grid.min_radius = r.f64();
  o.grid.max_radius = r.f64();
  o.radial_frequencies = int(r.u32());
  o.angular_frequencies = int(r.u32());
  o.neighbours = int(r.u32());
  o.min_votes = int(r.u32());
  o.min_correlation = r.f64();
  o.view_power = r.f64();
  o.inlier_distance = r.f64();
  o.bandwidths.direction = r.f64();
  o.bandwidths.alpha = r.f64();
  o.bandwidths.position = r.f64();
  o.bandwidths.log_scale = r.f64();
  try {
    check_options(o);
  } catch (const KnowledgeError& e) {
    r.fail(std::string("holds impossible options (") + e.what() + ")");
  }
  const std::uint64_t pole_duplicates = r.u64();
  const std::uint64_t view_count = r.u64();
  if (view_count > (std::uint64_t(1) << 32)) r.fail("holds an impossible view count (corrupt)");
  std::vector<View> views;
  for (std::uint64_t i = 0; i < view_count; ++i) {
    View v;
    v.id = r.u64();
    v.vote.label = read_view_label(r);
    v.vote.depth = r.f64();
    v.vote.focal = r.f64();
    v.reference.x = r.f64();
    v.reference.y = r.f64();
    views.push_back(v);
  }
  const std::uint64_t count = r.u64();
  const cv::Mat descriptors = r.matrix();
  const cv::Mat samples = r.matrix();
  const int dimension = int(log_polar_descriptor(
      cv::Mat::zeros(o.grid.radial_samples, o.grid.angular_samples, CV_64F), o).size());
  if (descriptors.type() != CV_32F || samples.type() != CV_32F || std::uint64_t(descriptors.rows) != count ||
      std::uint64_t(samples.rows) != count || (count > 0 && (descriptors.cols != dimension ||
                                                             samples.cols != o.grid.radial_samples * o.grid.angular_samples)))
    r.fail("holds prototype matrices of the wrong size or type (corrupt)");
  std::vector<cv::Point2d> positions(count);
  std::vector<std::uint32_t> view_of(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    positions[i].x = r.f64();
    positions[i].y = r.f64();
    view_of[i] = r.u32();
    if (view_of[i] >= views.size()) r.fail("prototype " + std::to_string(i) + " names no view (corrupt)");
  }
  if (!r.at_end()) r.fail("has data after its last prototype (corrupt)");
  options_ = o;
  sampler_ = std::make_unique<features::LogPolarSampler>(options_.grid);
  views_ = std::move(views);
  pole_duplicates_ = std::size_t(pole_duplicates);
  descriptors_ = Eigen::Map<const RowMatrix>(descriptors.ptr<float>(), descriptors.rows, count ? dimension : 0);
  samples_ = Eigen::Map<const RowMatrix>(samples.ptr<float>(), samples.rows, count ? samples.cols : 0);
  positions_ = std::move(positions);
  view_of_ = std::move(view_of);
  measure_object();
}

void LogPolarEstimator::refine_scale(PoseVoteMode& mode, const std::vector<PoseVote>& votes,
                                     const std::vector<std::uint32_t>& voters,
                                     const features::LogPolarPatches& query) const {
  // The pairs (prototype relative to its view's reference point, query point)
  // of the dominant view's votes, each point once.
  const View& view = views_[mode.dominant_view];
  std::vector<std::pair<cv::Point2d, cv::Point2d>> pairs;
  std::vector<char> used_query(query.patches.size(), 0);
  std::unordered_map<std::uint32_t, char> used_prototype;
  for (std::size_t v : mode.votes) {
    if (votes[v].view != mode.dominant_view || used_query[votes[v].feature] || used_prototype[voters[v]]) continue;
    used_query[votes[v].feature] = used_prototype[voters[v]] = 1;
    pairs.emplace_back(positions_[voters[v]] - view.reference, query.patches[votes[v].feature].keypoint.position);
  }
  if (pairs.size() < 3) return;
  Similarity2D fit = fit_similarity(pairs, true);
  std::vector<std::pair<cv::Point2d, cv::Point2d>> inliers;
  for (const auto& [p, q] : pairs)
    if (cv::norm(q - fit.apply(p)) <= options_.inlier_distance) inliers.emplace_back(p, q);
  if (inliers.size() < 3) return;
  double free_rms = 0, fixed_rms = 0;
  fit = fit_similarity(inliers, true, &free_rms);
  if (!(fit.scale > 0.5 && fit.scale < 2.0)) return;
  // The votes' scale, kept unless the fitted one explains the points much better.
  std::vector<std::pair<cv::Point2d, cv::Point2d>> scaled = inliers;
  for (auto& [p, q] : scaled) p *= mode.scale;
  fit_similarity(scaled, false, &fixed_rms);
  if (free_rms < 0.5 * fixed_rms) mode.scale = fit.scale;
}

ObjectHypotheses LogPolarEstimator::estimate(const cv::Mat& image, const CameraModel& camera, std::size_t count) const {
  ObjectHypotheses out;
  if (views_.empty() || positions_.empty() || count == 0) return out;
  const features::LogPolarPatches query = query_features(image);
  if (query.patches.empty()) return out;
  const Eigen::Index n = Eigen::Index(query.patches.size());
  RowMatrix q(n, descriptors_.cols());
  for (Eigen::Index i = 0; i < n; ++i)
    q.row(i) = log_polar_descriptor(query.patches[std::size_t(i)].magnitude, options_).transpose();
  // The index: every query against every prototype in one product.
  const RowMatrix similarity = q * descriptors_.transpose();

  const std::size_t k = std::min<std::size_t>(std::size_t(options_.neighbours), positions_.size());
  std::vector<PoseVote> votes;
  std::vector<std::uint32_t> voters;  // the prototype of each vote
  votes.reserve(std::size_t(n) * k);
  std::vector<std::uint32_t> order(positions_.size());
  std::unordered_map<std::uint32_t, features::LogPolarPatch> prototypes;
  for (Eigen::Index i = 0; i < n; ++i) {
    const float* row = similarity.row(i).data();
    std::iota(order.begin(), order.end(), 0u);
    std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(k), order.end(),
                      [row](std::uint32_t a, std::uint32_t b) { return row[a] > row[b] || (row[a] == row[b] && a < b); });
    const features::LogPolarPatch& patch = query.patches[std::size_t(i)];
    for (std::size_t m = 0; m < k; ++m) {
      const std::uint32_t p = order[m];
      if (row[p] < options_.min_correlation) break;
      auto found = prototypes.find(p);
      if (found == prototypes.end())
        found = prototypes.emplace(p, log_polar_patch_from_samples(cv::Mat(options_.grid.radial_samples, options_.grid.angular_samples, CV_32F, const_cast<float*>(samples_.row(p).data())))).first;
      const features::LogPolarRotationScale rs = sampler_->rotation_scale(patch, found->second);
      const View& view = views_[view_of_[p]];
      const double c = std::cos(rs.rotation) * rs.scale, s = std::sin(rs.rotation) * rs.scale;
      const cv::Point2d offset = view.reference - positions_[p];
      PoseVote vote;
      vote.theta = view.vote.label.theta;
      vote.phi = view.vote.label.phi;
      vote.alpha = rs.rotation;
      vote.u = patch.keypoint.position.x + c * offset.x - s * offset.y;
      vote.v = patch.keypoint.position.y + s * offset.x + c * offset.y;
      vote.log_scale = std::log(rs.scale);
      vote.weight = row[p];
      vote.view = view_of_[p];
      vote.feature = std::size_t(i);
      votes.push_back(vote);
      voters.push_back(p);
    }
  }
  std::vector<VoteView> vote_views;
  vote_views.reserve(views_.size());
  for (const View& v : views_) vote_views.push_back(v.vote);
  // More modes than hypotheses when ranked by location (location_ranking.hpp):
  // with several objects in the image, each one's best mode comes before any
  // second mode of one of them.
  const double radius = rank_by_location_ ? object_radius_ : 0.0;
  for (PoseVoteMode mode : cluster_pose_votes(votes, options_.bandwidths, radius > 0 ? 8 * count : count,
                                              std::size_t(options_.min_votes), options_.view_power)) {
    refine_scale(mode, votes, voters, query);
    const double confidence = double(mode.features) / double(n) * (1.0 - std::exp(-mode.support / 5.0));
    out.ranked.push_back(mode_hypothesis(mode, vote_views, camera, object_, kName, confidence));
  }
  rank_by_location(out, radius);
  if (out.ranked.size() > count) out.ranked.resize(count);
  return out;
}

}  // namespace visatec::pose
