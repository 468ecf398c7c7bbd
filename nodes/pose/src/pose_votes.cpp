#include "visatec/pose/pose_votes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Geometry>

#include "visatec/cluster/mean_shift.hpp"

namespace visatec::pose {

namespace {
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
}

std::vector<PoseVoteMode> cluster_pose_votes(const std::vector<PoseVote>& votes, const PoseVoteBandwidths& b,
                                             std::size_t max_modes, std::size_t min_votes) {
  std::vector<PoseVoteMode> out;
  if (votes.empty()) return out;
  Eigen::MatrixXd points(Eigen::Index(votes.size()), 6);
  Eigen::VectorXd weights(Eigen::Index(votes.size()));
  for (std::size_t i = 0; i < votes.size(); ++i) {
    const PoseVote& v = votes[i];
    const Eigen::Index r = Eigen::Index(i);
    points(r, 0) = v.theta;
    points(r, 1) = cluster::wrap(v.phi, kTwoPi);
    points(r, 2) = cluster::wrap(v.alpha, kTwoPi);
    points(r, 3) = v.u;
    points(r, 4) = v.v;
    points(r, 5) = v.log_scale;
    weights(r) = v.weight;
  }
  cluster::MeanShiftOptions options;
  options.min_votes = std::max<std::size_t>(min_votes, 1);
  options.max_modes = max_modes;
  const cluster::MeanShift shift({{"theta", b.theta},
                                  {"phi", b.phi, kTwoPi},
                                  {"alpha", b.alpha, kTwoPi},
                                  {"u", b.position},
                                  {"v", b.position},
                                  {"log_scale", b.log_scale}},
                                 options);
  for (const cluster::Mode& m : shift.cluster(points, weights)) {
    PoseVoteMode mode;
    mode.theta = m.position(0);
    mode.phi = std::remainder(m.position(1), kTwoPi);
    mode.alpha = std::remainder(m.position(2), kTwoPi);
    mode.u = m.position(3);
    mode.v = m.position(4);
    mode.scale = std::exp(m.position(5));
    mode.support = m.confidence;
    mode.votes = m.votes;
    std::set<std::size_t> features;
    std::map<std::size_t, double> per_view;
    for (std::size_t i : m.votes) {
      features.insert(votes[i].feature);
      per_view[votes[i].view] += votes[i].weight;
    }
    mode.features = features.size();
    mode.dominant_view = std::max_element(per_view.begin(), per_view.end(), [](const auto& a, const auto& c) {
                           return a.second < c.second;
                         })->first;
    out.push_back(std::move(mode));
  }
  return out;
}

Pose object_in_camera(const knowledge::ViewLabel& label, double alpha, double u, double v, double scale,
                      const CameraModel& camera, const VoteView& view) {
  const Eigen::Matrix3d trained = knowledge::half_sphere_view(label).inverse().rotation_matrix();
  const Eigen::Vector3d ray((u - camera.cx()) / camera.fx(), (v - camera.cy()) / camera.fy(), 1.0);
  const Eigen::Matrix3d onto_ray =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ray.normalized()).toRotationMatrix();
  const Eigen::Matrix3d rotation = onto_ray * Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitZ()).toRotationMatrix() * trained;
  const double depth = view.depth * (camera.fx() / view.focal) / std::max(scale, 1e-9);
  Eigen::Isometry3d cMo = Eigen::Isometry3d::Identity();
  cMo.linear() = rotation;
  cMo.translation() = depth * ray;
  return Pose::from_isometry(cMo);
}

ObjectHypothesis mode_hypothesis(const PoseVoteMode& mode, const std::vector<VoteView>& views,
                                 const CameraModel& camera, const std::string& object, const std::string& algorithm,
                                 double confidence) {
  const VoteView& view = views.at(mode.dominant_view);
  knowledge::ViewLabel label = view.label;
  label.theta = mode.theta;
  label.phi = mode.phi;
  ObjectHypothesis h;
  h.object = object;
  h.algorithm = algorithm;
  h.theta = mode.theta;
  h.phi = mode.phi;
  h.alpha = mode.alpha;
  h.scale = mode.scale;
  h.u = mode.u;
  h.v = mode.v;
  h.confidence = std::clamp(confidence, 0.0, 1.0);
  h.cMo = object_in_camera(label, mode.alpha, mode.u, mode.v, mode.scale, camera, view);
  return h;
}

}  // namespace visatec::pose
