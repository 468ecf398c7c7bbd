#include "visatec/fusion/multi_cue.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <Eigen/Geometry>

#include "visatec/cluster/mean_shift.hpp"
#include "visatec/knowledge/view_coordinates.hpp"

namespace visatec::fusion {

namespace {

bool positive(double value) { return std::isfinite(value) && value > 0.0; }

Eigen::Vector3d log_rotation(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd angle_axis(rotation);
  return angle_axis.angle() * angle_axis.axis();
}

Eigen::Matrix3d exp_rotation(const Eigen::Vector3d& vector) {
  const double angle = vector.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, vector / angle).toRotationMatrix();
}

struct Member {
  const ObjectHypothesis* hypothesis;
  double weight;  // confidence times the cue's weight
};

}  // namespace

std::string check_multi_cue_options(const MultiCueOptions& o, std::string* which) {
  auto fail = [which](const char* field, const char* why) {
    if (which) *which = field;
    return std::string(why);
  };
  if (!positive(o.position_bandwidth)) return fail("position_bandwidth", "must be positive");
  if (!positive(o.depth_bandwidth)) return fail("depth_bandwidth", "must be positive");
  if (!positive(o.rotation_bandwidth) || o.rotation_bandwidth > 0.5)
    return fail("rotation_bandwidth", "must be positive and at most 0.5 rad (the chart is a tangent space)");
  if (!(o.minimum_confidence >= 0.0 && o.minimum_confidence <= 1.0))
    return fail("minimum_confidence", "must be within [0, 1]");
  if (o.hypotheses < 1) return fail("hypotheses", "must be at least 1");
  return "";
}

ObjectHypotheses integrate_cues(const std::vector<Cue>& cues, const CameraModel& camera, const MultiCueOptions& o,
                                double reference_weight) {
  if (std::string which, why = check_multi_cue_options(o, &which); !why.empty())
    throw std::invalid_argument("multi-cue: " + which + " " + why);
  double total_weight = 0.0;
  std::map<std::string, std::vector<Member>> by_object;
  for (std::size_t c = 0; c < cues.size(); ++c) {
    const Cue& cue = cues[c];
    if (!(std::isfinite(cue.weight) && cue.weight >= 0.0))
      throw std::invalid_argument("multi-cue: cue " + std::to_string(c) + " has a negative or non-finite weight");
    total_weight += cue.weight;
    for (const ObjectHypothesis& h : cue.hypotheses.ranked) {
      const double weight = std::clamp(h.confidence, 0.0, 1.0) * cue.weight;
      if (h.confidence < o.minimum_confidence || weight <= 0.0 || !(h.cMo.translation.z() > 0.0)) continue;
      by_object[h.object].push_back({&h, weight});
    }
  }

  if (!(std::isfinite(reference_weight) && reference_weight >= 0.0))
    throw std::invalid_argument("multi-cue: the reference weight must be finite and not negative");
  if (reference_weight > 0.0) total_weight = reference_weight;
  ObjectHypotheses fused;
  if (total_weight <= 0.0) return fused;
  const cluster::MeanShift mean_shift(
      {{"u", o.position_bandwidth, 0.0},
       {"v", o.position_bandwidth, 0.0},
       {"depth", o.depth_bandwidth, 0.0},
       {"rotation_x", o.rotation_bandwidth, 0.0},
       {"rotation_y", o.rotation_bandwidth, 0.0},
       {"rotation_z", o.rotation_bandwidth, 0.0}},
      [] {
        cluster::MeanShiftOptions m;
        m.kernel = cluster::Kernel::gaussian;  // few votes: a smooth density costs nothing
        m.capture_radius = 0.0;
        return m;
      }());

  for (const auto& [object, members] : by_object) {
    const auto heaviest =
        std::max_element(members.begin(), members.end(), [](const Member& a, const Member& b) { return a.weight < b.weight; });
    const Eigen::Matrix3d reference = heaviest->hypothesis->cMo.rotation_matrix();
    Eigen::MatrixXd points(Eigen::Index(members.size()), 6);
    Eigen::VectorXd weights(Eigen::Index(members.size()));
    for (std::size_t i = 0; i < members.size(); ++i) {
      const Pose& cMo = members[i].hypothesis->cMo;
      const auto row = Eigen::Index(i);
      points(row, 0) = camera.fx() * cMo.translation.x() / cMo.translation.z() + camera.cx();
      points(row, 1) = camera.fy() * cMo.translation.y() / cMo.translation.z() + camera.cy();
      points(row, 2) = cMo.translation.z();
      points.block<1, 3>(row, 3) = log_rotation(reference.transpose() * cMo.rotation_matrix()).transpose();
      weights(row) = members[i].weight;
    }
    for (const cluster::Mode& mode : mean_shift.cluster(points, weights)) {
      const Eigen::VectorXd& m = mode.position;
      const Eigen::Vector3d ray((m(0) - camera.cx()) / camera.fx(), (m(1) - camera.cy()) / camera.fy(), 1.0);
      Eigen::Isometry3d cMo = Eigen::Isometry3d::Identity();
      cMo.linear() = reference * exp_rotation(m.segment<3>(3));
      cMo.translation() = m(2) * ray;

      ObjectHypothesis h;
      h.object = object;
      h.algorithm = kMultiCueAlgorithm;
      h.cMo = Pose::from_isometry(cMo);
      knowledge::set_view_labels(h, camera);
      double scale = 0.0;
      for (std::size_t vote : mode.votes) scale += members[vote].weight * members[vote].hypothesis->scale;
      h.scale = mode.weight > 0.0 ? scale / mode.weight : 1.0;
      h.confidence = std::clamp(mode.confidence / total_weight, 0.0, 1.0);
      fused.ranked.push_back(std::move(h));
    }
  }
  fused.rank();
  if (fused.ranked.size() > o.hypotheses) fused.ranked.resize(o.hypotheses);
  return fused;
}

ObjectHypothesis extend_in_plane(const ObjectHypothesis& in_plane, const ObjectHypothesis& best_3d,
                                 const CameraModel& camera) {
  // Both rotations as seen centred (the ray rotation taken off), then the twist
  // about the optical axis that takes the 3D one towards the 2D one (swing-twist
  // decomposition): the in-plane rotation the 2D algorithm measured, in a form
  // that does not depend on how theta, phi and alpha share it.
  const auto ray = [&](const Pose& cMo) { return Eigen::Vector3d(cMo.translation / cMo.translation.z()); };
  const Eigen::Vector3d ray_2d = ray(in_plane.cMo), ray_3d = ray(best_3d.cMo);
  const Eigen::Matrix3d centred_2d = knowledge::rotation_onto(ray_2d).transpose() * in_plane.cMo.rotation_matrix();
  const Eigen::Matrix3d centred_3d = knowledge::rotation_onto(ray_3d).transpose() * best_3d.cMo.rotation_matrix();
  const Eigen::Quaterniond delta(centred_2d * centred_3d.transpose());
  const double twist = 2.0 * std::atan2(delta.z(), delta.w());
  Eigen::Isometry3d cMo = Eigen::Isometry3d::Identity();
  cMo.linear() = knowledge::rotation_onto(ray_2d) * Eigen::AngleAxisd(twist, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                 centred_3d;
  cMo.translation() = best_3d.cMo.translation.z() * ray_2d;

  ObjectHypothesis out = best_3d;
  out.algorithm = in_plane.algorithm;
  out.cMo = Pose::from_isometry(cMo);
  knowledge::set_view_labels(out, camera);
  out.confidence = in_plane.confidence;
  return out;
}

std::vector<ObjectHypotheses> with_in_plane(std::vector<ObjectHypotheses> estimates, const ObjectHypotheses* in_plane,
                                            const CameraModel& camera) {
  if (!in_plane || in_plane->empty()) return estimates;
  const ObjectHypothesis* best = nullptr;
  for (const auto& e : estimates)
    if (!e.empty() && (!best || e.ranked.front().confidence > best->confidence)) best = &e.ranked.front();
  if (!best) return estimates;
  ObjectHypotheses extended;
  for (const auto& h : in_plane->ranked) extended.ranked.push_back(extend_in_plane(h, *best, camera));
  estimates.push_back(std::move(extended));
  return estimates;
}

}  // namespace visatec::fusion
