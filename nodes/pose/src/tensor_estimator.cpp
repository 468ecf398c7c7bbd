#include "visatec/pose/tensor_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "visatec/cluster/mean_shift.hpp"
#include "visatec/knowledge/database_file.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/pose/similarity_2d.hpp"

namespace visatec::pose {

namespace {

constexpr double kPi = 3.14159265358979323846;
using knowledge::KnowledgeError;

cv::Mat to_grey(const cv::Mat& image) {
  if (image.empty()) throw KnowledgeError("tensor: empty image");
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else
    grey = image;
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  return grey;
}

// The rotation taking the optical axis to `direction`, the shortest way.
Eigen::Matrix3d rotation_onto(const Eigen::Vector3d& direction) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), direction.normalized()).toRotationMatrix();
}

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
                   o.theta_bandwidth, o.phi_bandwidth, o.alpha_bandwidth, o.position_bandwidth, o.log_scale_bandwidth,
                   o.half_confidence_votes, o.max_alpha})
    w.f64(x);
  w.u64(o.min_votes);
  w.u32(o.interpolate ? 1 : 0);
  w.u32(std::uint32_t(o.kernel));
  w.u32(o.weigh_matches ? 1 : 0);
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
                    &o.max_scale, &o.theta_bandwidth, &o.phi_bandwidth, &o.alpha_bandwidth, &o.position_bandwidth,
                    &o.log_scale_bandwidth, &o.half_confidence_votes, &o.max_alpha})
    *x = r.f64();
  o.min_votes = std::size_t(r.u64());
  o.interpolate = r.u32() != 0;
  const std::uint32_t kernel = r.u32();
  if (kernel > std::uint32_t(cluster::Kernel::gaussian)) r.fail("names an unknown mean-shift kernel (corrupt)");
  o.kernel = cluster::Kernel(kernel);
  o.weigh_matches = r.u32() != 0;
  return o;
}

}  // namespace

std::string check_tensor_options(const TensorEstimatorOptions& o) {
  auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  if (o.matches < 1 || o.matches > 1000) return "matches must be within 1..1000";
  if (o.max_features < 0) return "max_features must not be negative";
  if (!positive(o.max_match_distance)) return "max_match_distance must be positive";
  if (!(positive(o.min_scale) && o.max_scale > o.min_scale && std::isfinite(o.max_scale)))
    return "need 0 < min_scale < max_scale";
  for (double b : {o.theta_bandwidth, o.phi_bandwidth, o.alpha_bandwidth, o.position_bandwidth, o.log_scale_bandwidth})
    if (!positive(b)) return "every bandwidth must be positive";
  if (o.alpha_bandwidth > kPi / 2 || o.phi_bandwidth > kPi / 2) return "angle bandwidths must be at most 90 deg";
  if (!positive(o.half_confidence_votes)) return "half_confidence_votes must be positive";
  if (!(o.max_alpha > 0 && o.max_alpha <= kPi)) return "max_alpha must be within (0, pi]";
  if (o.doublets.neighbours < 1 || !(o.doublets.min_distance >= 0 && o.doublets.max_distance > o.doublets.min_distance))
    return "doublets need neighbours >= 1 and 0 <= min_distance < max_distance";
  return "";
}

DoubletDescriptor doublet_descriptor(double alpha1, double alpha2, double beta1, double beta2) {
  return {float(alpha1), float(alpha2), float(std::cos(beta1)), float(std::sin(beta1)), float(std::cos(beta2)),
          float(std::sin(beta2))};
}

std::vector<TensorVoteMode> cluster_tensor_votes(const std::vector<TensorVote>& votes,
                                                 const TensorEstimatorOptions& o, double phi_period,
                                                 std::size_t max_modes) {
  std::vector<TensorVoteMode> out;
  if (votes.empty()) return out;
  std::vector<cluster::Dimension> dimensions = {
      {"theta", o.theta_bandwidth, 0.0},         {"phi", o.phi_bandwidth, phi_period},
      {"alpha", o.alpha_bandwidth, 2 * kPi},     {"x", o.position_bandwidth, 0.0},
      {"y", o.position_bandwidth, 0.0},          {"log_scale", o.log_scale_bandwidth, 0.0}};
  cluster::MeanShiftOptions ms;
  ms.min_votes = std::max<std::size_t>(1, o.min_votes);
  ms.kernel = o.kernel;
  ms.max_modes = max_modes;
  const cluster::MeanShift shift(std::move(dimensions), ms);
  Eigen::MatrixXd points(Eigen::Index(votes.size()), 6);
  Eigen::VectorXd weights(Eigen::Index(votes.size()));
  for (std::size_t i = 0; i < votes.size(); ++i) {
    const TensorVote& v = votes[i];
    const Eigen::Index row = Eigen::Index(i);
    points(row, 0) = v.theta;
    points(row, 1) = cluster::wrap(v.phi, phi_period);
    points(row, 2) = cluster::wrap(v.alpha, 2 * kPi);
    points(row, 3) = v.x;
    points(row, 4) = v.y;
    points(row, 5) = v.log_scale;
    weights(row) = v.weight;
  }
  const std::vector<cluster::Mode> modes = shift.cluster(points, weights);
  const Eigen::Vector<double, 6> bandwidth(o.theta_bandwidth, o.phi_bandwidth, o.alpha_bandwidth, o.position_bandwidth,
                                           o.position_bandwidth, o.log_scale_bandwidth);
  const std::array<double, 6> periods = {0.0, phi_period, 2 * kPi, 0.0, 0.0, 0.0};
  for (const cluster::Mode& mode : modes) {
    TensorVoteMode m;
    m.theta = mode.position(0);
    m.phi = mode.position(1);
    m.alpha = std::remainder(mode.position(2), 2 * kPi);
    m.x = mode.position(3);
    m.y = mode.position(4);
    m.scale = std::exp(mode.position(5));
    m.votes = mode.weight;
    m.effective_votes = mode.confidence;
    m.confidence = mode.confidence / (mode.confidence + o.half_confidence_votes);
    // The mode's training view (its depth and, without interpolation, its
    // labels): the one with the most weight among the votes that agree with
    // the mode on the image similarity (alpha, x, y, scale within one
    // bandwidth), weighed by 1 - r^2 of their labels' distance from the mode's.
    std::vector<std::size_t> agreeing;
    for (std::size_t i = 0; i < votes.size(); ++i) {
      double r2 = 0;
      for (int d = 2; d < 6; ++d) {
        const double diff = cluster::difference(points(Eigen::Index(i), d), mode.position(d), periods[std::size_t(d)]);
        r2 += (diff / bandwidth(d)) * (diff / bandwidth(d));
      }
      if (r2 < 1.0) agreeing.push_back(i);
    }
    // The label kernel: 1 - r^2 within the (theta, phi) bandwidth ellipse.
    auto label_weight = [&](std::size_t i, double theta, double phi) {
      const double dt = (points(Eigen::Index(i), 0) - theta) / o.theta_bandwidth;
      const double dp = cluster::difference(points(Eigen::Index(i), 1), phi, phi_period) / o.phi_bandwidth;
      return std::max(0.0, 1.0 - dt * dt - dp * dp);
    };
    std::map<std::uint32_t, double> by_view;
    for (std::size_t i : agreeing) by_view[votes[i].view] += votes[i].weight * label_weight(i, m.theta, m.phi);
    double most = -1;
    for (const auto& [view, weight] : by_view)
      if (weight > most) most = weight, m.view = view;
    out.push_back(m);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const TensorVoteMode& a, const TensorVoteMode& b) { return a.confidence > b.confidence; });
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
    view.label = v.label;
    view.cMo = v.cMo;
    view.focal = v.camera.fx();
    view.reference = v.camera.project(v.cMo.translation);
    const features::TensorDoublets doublets = image_doublets(to_grey(v.image), options_);
    if (doublets.empty())
      throw KnowledgeError("tensor: training view " + std::to_string(v.id) + " gives no tensor doublets");
    const std::uint32_t index = std::uint32_t(views_.size());
    views_.push_back(view);
    for (const features::TensorDoublet& d : doublets)
      prototypes_.push_back({index, float(d.alpha1), float(d.alpha2), float(d.beta1), float(d.beta2),
                             float(d.first_position.x), float(d.first_position.y), float(d.second_position.x),
                             float(d.second_position.y)});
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
}

double TensorEstimator::phi_period() const {
  // phi goes round when the trained azimuths (off the pole) leave no gap
  // wider than their own step: then 0 and 350 deg are neighbours.
  std::set<double> phis;
  for (const View& v : views_)
    if (v.label.theta > 1e-9) phis.insert(cluster::wrap(v.label.phi, 2 * kPi));
  if (phis.size() < 3) return 0.0;
  double smallest = 2 * kPi, widest = 0.0;
  for (auto it = std::next(phis.begin()); it != phis.end(); ++it) {
    const double gap = *it - *std::prev(it);
    smallest = std::min(smallest, gap), widest = std::max(widest, gap);
  }
  const double around = *phis.begin() + 2 * kPi - *phis.rbegin();
  return around <= std::max(smallest, widest) + 1e-9 ? 2 * kPi : 0.0;
}

void TensorEstimator::save(const std::filesystem::path& file) const {
  knowledge::DatabaseWriter w;
  w.text(object_);
  write_options(w, options_);
  w.u64(views_.size());
  for (const View& v : views_) {
    w.u64(v.id);
    for (double x : {v.label.theta, v.label.phi, v.label.roll, v.label.distance}) w.f64(x);
    for (double x : v.cMo.to_array()) w.f64(x);
    for (double x : {v.focal, v.reference.x, v.reference.y}) w.f64(x);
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
    v.label.theta = r.f64();
    v.label.phi = r.f64();
    v.label.roll = r.f64();
    v.label.distance = r.f64();
    std::array<double, 6> pose;
    for (double& x : pose) x = r.f64();
    v.cMo = Pose::from_array(pose);
    v.focal = r.f64();
    v.reference.x = r.f64();
    v.reference.y = r.f64();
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

std::vector<TensorVote> TensorEstimator::votes(const cv::Mat& image) const {
  std::vector<TensorVote> out;
  if (prototypes_.empty()) return out;
  const cv::Mat grey = to_grey(image);
  const features::TensorDoublets doublets = image_doublets(grey, options_);
  const double min_log = std::log(options_.min_scale), max_log = std::log(options_.max_scale);
  std::vector<std::pair<std::size_t, float>> matches;
  const double max_distance2 = options_.max_match_distance * options_.max_match_distance;
  for (const features::TensorDoublet& d : doublets) {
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
      TensorVote vote;
      vote.theta = view.label.theta;
      vote.phi = view.label.phi;
      vote.alpha = similarity.angle;
      vote.x = reference.x;
      vote.y = reference.y;
      vote.log_scale = log_scale;
      vote.view = p.view;
      vote.weight = options_.weigh_matches ? 1.0 - double(distance2) / max_distance2 : 1.0;
      if (!(vote.weight > 0)) continue;
      out.push_back(vote);
    }
  }
  return out;
}

ObjectHypotheses TensorEstimator::estimate(const cv::Mat& image, const CameraModel& camera, std::size_t count) const {
  ObjectHypotheses out;
  if (views_.empty() || count == 0) return out;
  const std::vector<TensorVoteMode> modes = cluster_tensor_votes(votes(image), options_, phi_period(), count);
  for (const TensorVoteMode& m : modes) {
    if (out.ranked.size() >= count) break;
    const View& view = views_[m.view];
    knowledge::ViewLabel label = view.label;
    if (options_.interpolate) label.theta = m.theta, label.phi = m.phi;
    ObjectHypothesis h;
    h.object = object_;
    h.algorithm = kName;
    h.theta = label.theta;
    h.phi = label.phi;
    h.alpha = m.alpha;
    h.scale = m.scale;
    h.u = m.x;
    h.v = m.y;
    h.confidence = std::clamp(m.confidence, 0.0, 1.0);
    // cMo as knowledge::NearestViewEstimator builds it: the (interpolated)
    // view's rotation, turned by alpha about the optical axis and onto the ray
    // through (u, v), at the training depth scaled by focal lengths and scale.
    const Eigen::Matrix3d trained = knowledge::half_sphere_view(label).inverse().rotation_matrix();
    const Eigen::Vector3d ray((h.u - camera.cx()) / camera.fx(), (h.v - camera.cy()) / camera.fy(), 1.0);
    const Eigen::Matrix3d rotation =
        rotation_onto(ray) * Eigen::AngleAxisd(h.alpha, Eigen::Vector3d::UnitZ()).toRotationMatrix() * trained;
    const double depth = view.cMo.translation.z() * (camera.fx() / view.focal) / h.scale;
    Eigen::Isometry3d cMo = Eigen::Isometry3d::Identity();
    cMo.linear() = rotation;
    cMo.translation() = depth * ray;
    h.cMo = Pose::from_isometry(cMo);
    out.ranked.push_back(std::move(h));
  }
  return out;
}

}  // namespace visatec::pose
