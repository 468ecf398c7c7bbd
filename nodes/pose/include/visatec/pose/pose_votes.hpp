#pragma once
// The six-dimensional vote space of the feature-based pose estimators (seed
// 4.2.2, 4.3.3): every match of a query feature to a training prototype votes
// for the training view's pose angles (theta, phi), the in-plane rotation alpha,
// the image position (u, v) of the object's reference point and the scale
// against the training view. Mean-shift (visatec_cluster) finds the modes; each
// becomes an ObjectHypothesis whose cMo is composed from the labels, the vote
// and the camera like the reference estimator's (knowledge::NearestViewEstimator).
//
// The space mean-shift runs in is the seed's six dimensions in other
// coordinates, chosen so that views near the pole do not split a cluster:
// (theta cos phi, theta sin phi) is the view direction on the polar map of the
// half-sphere (all views at theta = 0 are one point there, as they are one
// direction), and alpha + phi cos(theta) is the in-plane rotation against the
// camera frame carried along phi: the training view at phi + d looks like the
// view at phi turned by d cos(theta) (exactly d at the pole, where views of
// different phi differ only by that rotation), so votes of neighbouring views
// for one pose agree in it. Without this, phi and alpha trade against each
// other near theta = 0 and the votes of the pole's views scatter along a line.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/cluster/mean_shift.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/knowledge/view_grid.hpp"

namespace visatec::pose {

struct PoseVote {
  double theta = 0, phi = 0, alpha = 0;  // radians
  double u = 0, v = 0;                   // pixels: the reference point's position
  double log_scale = 0;                  // log of the size against the training view
  double weight = 1;
  std::size_t view = 0;     // the training view that cast it (the estimator's index)
  std::size_t feature = 0;  // the query feature that cast it
};

// Mean-shift bandwidths (flat kernel: the window's radius in each axis).
struct PoseVoteBandwidths {
  double direction = 12.0 * 3.14159265358979323846 / 180.0;  // radians, of theta cos phi and theta sin phi
  double alpha = 12.0 * 3.14159265358979323846 / 180.0;
  double position = 12.0;  // pixels
  double log_scale = 0.25;
};

// A training view as a vote's mode needs it for cMo.
struct VoteView {
  knowledge::ViewLabel label;
  double depth = 0.4;  // metres: the reference point's z in the training camera
  double focal = 1.0;  // fx of the training camera
};

struct PoseVoteMode {
  double theta = 0, phi = 0, alpha = 0, u = 0, v = 0, scale = 1;
  double support = 0;             // mean-shift confidence: the effective number of votes
  std::size_t features = 0;       // distinct query features among its votes
  std::size_t dominant_view = 0;  // the training view with the most vote weight in it
  std::vector<std::size_t> votes; // indices into the votes
};

// A mean-shift mode over axes 2-5 = (alpha + phi cos theta, u, v, log scale)
// as a PoseVoteMode, its view direction given (each estimator's first two axes
// differ): alpha, u, v, scale, support, votes, the distinct features and the
// dominant view. `per_view` (optional) receives the votes' weight per view.
PoseVoteMode pose_vote_mode(const cluster::Mode& mode, double theta, double phi, const std::vector<PoseVote>& votes,
                            std::map<std::size_t, double>* per_view = nullptr);

// The modes of `votes`, best (highest support) first, at most max_modes, each
// with at least min_votes votes; phi in (-pi, pi], 0 for theta = 0. With
// view_power > 0 a mode's theta and phi are the centroid (on the polar map) of
// the training views whose votes ended in it, each weighted by the sum of its
// votes' weights to that power; 0: the mean-shift position.
std::vector<PoseVoteMode> cluster_pose_votes(const std::vector<PoseVote>& votes, const PoseVoteBandwidths& bandwidths,
                                             std::size_t max_modes, std::size_t min_votes = 3, double view_power = 0);

// cMo of an object seen like `view` (its label: theta, phi, roll), turned by
// alpha about the optical axis, its reference point at pixel (u, v), `scale`
// times as large as in training: the rotation of the view, turned by alpha and
// onto the ray through (u, v), at the training depth scaled by the focal
// lengths and the scale (the reference estimator's composition).
Pose object_in_camera(const knowledge::ViewLabel& label, double alpha, double u, double v, double scale,
                      const CameraModel& camera, const VoteView& view);

// A hypothesis of `object` by `algorithm` from a mode; label's theta and phi
// are the mode's, its roll and distance the dominant view's.
ObjectHypothesis mode_hypothesis(const PoseVoteMode& mode, const std::vector<VoteView>& views,
                                 const CameraModel& camera, const std::string& object, const std::string& algorithm,
                                 double confidence);

}  // namespace visatec::pose
