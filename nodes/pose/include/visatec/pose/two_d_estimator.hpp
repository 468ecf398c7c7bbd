#pragma once
// The 2D algorithm of the demonstrator (seed 6.2, for state 4: centring in the
// tangent plane of the optimal view): Harris points described by rotation
// invariant local features, the structure multivector's (seed 2.6) and the
// Cartesian differential invariants' (seed 2.4), trained on a single view; a
// query gives only the in-plane rotation alpha and the image position of the
// object's reference point, with a fit value (table 6.1: roll, x, y).
//
// Which view: the one of id `options.view_id` when set; otherwise the render
// at the knowledge base's optimal view when the views hold it
// (LabelledView::optimal: a view between the training views, chosen after
// training; pose::find_optimal_view trains this estimator again on it);
// otherwise the view nearest theta = 0 among all views it was trained with
// (smallest theta, then smallest phi, then smallest id: the same choice
// whether the views came in one training run or several). While a base has no
// optimal view, the view straight above the object is the natural stand-in.
//
// Descriptor of a point (rotation invariant): at each of `sigmas`, the
// invariants IR3..IR9 in their gauge form divided by the gradient's powers and
// once more by Lw (Lvv/Lw, Lvw/Lw, Lww/Lw, Lvvv/Lw, Lvvw/Lw, Lvww/Lw,
// Lwww/Lw: independent of contrast), each squashed by atan; then the structure
// multivector's minor share minor/(major + minor) and its major phase as
// (cos, |sin|): the multivector's orientation is defined modulo pi, and
// turning it by pi flips the sign of the odd part, hence of the phase. Each match of a query point to one of its `neighbours` nearest
// trained points (Euclidean) votes for alpha (the difference of the gradient
// directions at the largest sigma) and for the position (the trained point's
// offset to the reference point, turned by alpha). Mean-shift (pose_votes.hpp)
// gives the modes; each is refined by a least-squares rigid fit (rotation and
// translation, the scale is the trained one) of its matched point pairs,
// repeated over the pairs within `inlier_distance` of the fit.
//
// Fit value (the hypothesis' confidence, in [0, 1]): the share of the trained
// view's points matched within inlier_distance by the rigid fit, times
// exp(-(rms / inlier_distance)^2) of those pairs' RMS residual.
//
// The hypothesis carries theta, phi and cMo of the trained view turned by
// alpha and moved to (u, v) at the trained scale, so that state 4 can take it
// as a 6-DOF pose near the optimal view.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "visatec/features/harris.hpp"
#include "visatec/features/structure_multivector.hpp"
#include "visatec/knowledge/trainable_estimator.hpp"
#include "visatec/pose/pose_votes.hpp"

namespace visatec::pose {

struct TwoDEstimatorOptions {
  features::HarrisOptions harris = [] {
    features::HarrisOptions h;
    h.threshold = 0.01;
    h.nms_radius = 4;
    h.max_keypoints = 100;
    h.subpixel = true;
    return h;
  }();
  std::vector<double> sigmas{1.5, 3.0};  // Cartesian invariants' scales, pixels
  features::StructureMultivectorOptions multivector;
  int neighbours = 2;              // trained points each query point votes with
  double alpha_bandwidth = 10.0 * 3.14159265358979323846 / 180.0;
  double position_bandwidth = 8.0;  // pixels
  double inlier_distance = 3.0;     // pixels, of the rigid fit
  int min_votes = 3;
  std::optional<std::size_t> view_id;  // train on this view; none: the view nearest theta = 0
};

// Descriptors of `keypoints` in `grey` (CV_64F, [0, 1]): one row each, and each
// one's gradient direction at the largest sigma (radians).
struct TwoDFeatures {
  std::vector<cv::Point2d> positions;
  Eigen::MatrixXd descriptors;
  std::vector<double> directions;
};
TwoDFeatures two_d_features(const cv::Mat& grey, const TwoDEstimatorOptions& options);

class TwoDEstimator : public knowledge::TrainableEstimator {
 public:
  static constexpr const char* kName = "two_d";
  static constexpr std::uint32_t kVersion = 1;

  explicit TwoDEstimator(std::string object, TwoDEstimatorOptions options = {});

  std::string name() const override { return kName; }
  bool in_plane_only() const override { return true; }
  std::uint32_t database_version() const override { return kVersion; }
  void train(const std::vector<knowledge::LabelledView>& views) override;
  // 1 once trained: it keeps a single view.
  std::size_t trained_views() const override { return trained_ ? 1 : 0; }
  void save(const std::filesystem::path& file) const override;
  void load(const std::filesystem::path& file) override;
  ObjectHypotheses estimate(const cv::Mat& image, const CameraModel& camera, std::size_t count = 5) const override;

  const TwoDEstimatorOptions& options() const { return options_; }
  // The id and label of the view it was trained on (meaningful once trained).
  std::size_t trained_view_id() const { return view_id_; }
  const knowledge::ViewLabel& trained_label() const { return view_.label; }
  std::size_t trained_points() const { return features_.positions.size(); }

 private:
  std::string object_;
  TwoDEstimatorOptions options_;
  bool trained_ = false;
  std::size_t view_id_ = 0;
  VoteView view_;
  cv::Point2d reference_;
  TwoDFeatures features_;
};

}  // namespace visatec::pose
