#include "visatec/pose/pose_votes.hpp"

#include "visatec/knowledge/view_coordinates.hpp"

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

PoseVoteMode pose_vote_mode(const cluster::Mode& m, double theta, double phi, const std::vector<PoseVote>& votes,
                            std::map<std::size_t, double>* per_view_out) {
  PoseVoteMode mode;
  mode.theta = theta;
  mode.phi = phi;
  mode.alpha = std::remainder(m.position(2) - phi * std::cos(theta), kTwoPi);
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
  if (!per_view.empty())
    mode.dominant_view = std::max_element(per_view.begin(), per_view.end(), [](const auto& a, const auto& c) {
                           return a.second < c.second;
                         })->first;
  if (per_view_out) *per_view_out = std::move(per_view);
  return mode;
}

std::vector<PoseVoteMode> cluster_pose_votes(const std::vector<PoseVote>& votes, const PoseVoteBandwidths& b,
                                             std::size_t max_modes, std::size_t min_votes, double view_power) {
  std::vector<PoseVoteMode> out;
  if (votes.empty()) return out;
  Eigen::MatrixXd points(Eigen::Index(votes.size()), 6);
  Eigen::VectorXd weights(Eigen::Index(votes.size()));
  for (std::size_t i = 0; i < votes.size(); ++i) {
    const PoseVote& v = votes[i];
    const Eigen::Index r = Eigen::Index(i);
    // (theta, phi) as a point of the half-sphere's polar map, alpha against the
    // frame carried along phi (see the header).
    points(r, 0) = v.theta * std::cos(v.phi);
    points(r, 1) = v.theta * std::sin(v.phi);
    points(r, 2) = cluster::wrap(v.alpha + v.phi * std::cos(v.theta), kTwoPi);
    points(r, 3) = v.u;
    points(r, 4) = v.v;
    points(r, 5) = v.log_scale;
    weights(r) = v.weight;
  }
  cluster::MeanShiftOptions options;
  options.min_votes = std::max<std::size_t>(min_votes, 1);
  options.max_modes = max_modes;
  const cluster::MeanShift shift({{"theta cos phi", b.direction},
                                  {"theta sin phi", b.direction},
                                  {"alpha + phi cos theta", b.alpha, kTwoPi},
                                  {"u", b.position},
                                  {"v", b.position},
                                  {"log_scale", b.log_scale}},
                                 options);
  for (const cluster::Mode& m : shift.cluster(points, weights)) {
    const double theta = std::hypot(m.position(0), m.position(1));
    std::map<std::size_t, double> per_view;
    PoseVoteMode mode = pose_vote_mode(m, theta, theta > 1e-12 ? std::atan2(m.position(1), m.position(0)) : 0.0,
                                       votes, &per_view);
    if (view_power > 0) {
      // The view direction refined between the training views that voted for
      // the mode: their centroid on the polar map, each weighted by its votes'
      // weight to the power view_power (the mean-shift position weighs every
      // vote alike, so the many views at the edge of the window pull it
      // toward the centre of the grid cell).
      std::map<std::size_t, std::pair<double, double>> where;
      for (std::size_t i : m.votes)
        where[votes[i].view] = {votes[i].theta * std::cos(votes[i].phi), votes[i].theta * std::sin(votes[i].phi)};
      double sx = 0, sy = 0, sw = 0;
      for (const auto& [view, w] : per_view) {
        const double ww = std::pow(w, view_power);
        sx += ww * where[view].first, sy += ww * where[view].second, sw += ww;
      }
      sx /= sw, sy /= sw;
      const double consistent = m.position(2);
      mode.theta = std::hypot(sx, sy);
      mode.phi = mode.theta > 1e-12 ? std::atan2(sy, sx) : 0.0;
      mode.alpha = std::remainder(consistent - mode.phi * std::cos(mode.theta), kTwoPi);
    }
    out.push_back(std::move(mode));
  }
  return out;
}

Pose object_in_camera(const knowledge::ViewLabel& label, double alpha, double u, double v, double scale,
                      const CameraModel& camera, const VoteView& view) {
  // alpha is against the (possibly rolled) training view.
  knowledge::ViewCoordinates coordinates;
  coordinates.theta = label.theta;
  coordinates.phi = label.phi;
  coordinates.alpha = alpha - label.roll;
  coordinates.u = u;
  coordinates.v = v;
  coordinates.depth = view.depth * (camera.fx() / view.focal) / std::max(scale, 1e-9);
  return knowledge::cMo_from_view(coordinates, camera);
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
