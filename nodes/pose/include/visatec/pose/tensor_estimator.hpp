#pragma once
// The tensor-doublet pose estimator of seed 4.2 ("tensor").
//
// Training (4.2.2): scene-tensor features (2.1.4, sigma 1 and 2, x0 = 1,
// l0 = 50) of every training view are joined into tensor doublets (2.1.6: each
// feature with its 3 nearest within 3..50 px); each doublet is a prototype with
// its four invariants, the view's labels (theta, phi) and its two point
// positions. Query: every doublet of the image finds its k nearest prototypes in
// doublet space (an exact k-d tree, kd_tree.hpp); each match gives the
// similarity t, s, R of eq. 4.10 (pq = t + s R pp) from its two points, and
// votes in the six-dimensional space (theta, phi, alpha, u, v, log scale), where
// (u, v) is the prototype view's reference point moved by the similarity.
// Mean-shift (cluster_tensor_votes, with alpha carried along phi so that phi
// trades less against alpha near the pole) finds the modes; the best `count`
// (or, ranked by location, the first `count`: location_ranking.hpp) become
// hypotheses with cMo from labels, vote and camera (pose_votes.hpp).
//
// Readings and additions:
//  - Doublet space: (alpha1, alpha2) as they are and each beta as the point
//    (cos beta, sin beta), so that the Euclidean distance is the angle
//    difference for small differences and betas near +-pi are near each other.
//    The doublets' first/second order comes from the features' ranking, which
//    differs between images, so each prototype is stored both ways round.
//  - theta and phi between the training views: the mode of the flat kernel is
//    the mean of the votes within a bandwidth of it, so neighbouring training
//    views that both vote for the query interpolate its labels by their votes;
//    with refine_views each mode is then refined by appearance between the
//    training views (view_interpolation.hpp), which moves theta and phi by the
//    image rather than by the counts of agreeing votes.
//  - Confidence: the mode's effective number of votes E (cluster::Mode::confidence,
//    the seed's "estimated probability of the cluster mean times the number of
//    votes") mapped to [0, 1] as E / (E + half_confidence_votes): it does not
//    depend on how many other votes the image had.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "visatec/features/scene_tensor.hpp"
#include "visatec/features/tensor_doublets.hpp"
#include "visatec/knowledge/trainable_estimator.hpp"
#include "visatec/pose/kd_tree.hpp"
#include "visatec/pose/pose_votes.hpp"
#include "visatec/pose/view_interpolation.hpp"

namespace visatec::pose {

struct TensorEstimatorOptions {
  features::SceneTensorOptions features;   // seed 4.2.1 defaults
  // Each feature joined with its 10 nearest within 3..150 px, not the seed's 3
  // within 50 (4.2.1): the rounded socket gives only about 40 scene-tensor
  // features at 320x240, and with the seed's numbers the half-sphere views get
  // 90 doublets each, too few votes to interpolate between training views
  // (validation views: theta MAE 2.1 deg against 1.2 with these, see the README).
  features::TensorDoubletOptions doublets = {10, 3.0, 150.0};
  int max_features = 200;                   // strongest features used per image (0: all)
  int matches = 8;                          // k of the KNN: prototypes per query doublet
  double max_match_distance = 0.25;         // in doublet space (about radians)
  double min_scale = 0.5, max_scale = 2.0;  // votes outside are dropped
  // In-plane rotations beyond +-max_alpha are dropped (radians; pi: any). For a
  // camera whose roll against the object is known within a range (an upright
  // object), as the seed's test views are.
  double max_alpha = 3.14159265358979323846;
  // Mean-shift bandwidths (flat kernel: the window's radius).
  // Mean-shift bandwidths (flat kernel), wide enough that the votes of the
  // training views around a query (10 deg apart in the seed's grid) fall into
  // one mode: `direction` is theta's, then alpha's, position's, log scale's.
  PoseVoteBandwidths bandwidths = {15.0 * 3.14159265358979323846 / 180.0, 20.0 * 3.14159265358979323846 / 180.0,
                                   16.0, 0.15};
  double phi_bandwidth = 20.0 * 3.14159265358979323846 / 180.0;
  // A match's vote weighs 1 - (d / max_match_distance)^2 for its distance d in
  // doublet space (false: every vote 1).
  bool weigh_matches = true;
  // A mode whose reference point lies within this of a better mode's (pixels)
  // is no further hypothesis: the five guesses go to different places. 0: keep
  // all. Ranked by location (set_rank_by_location) the modes are all kept and
  // this is the location radius's lower bound.
  double min_separation = 32.0;
  // Each training view is also taken at ratio^k times its size, k = -steps..steps,
  // its doublets stored in the view's own pixels: the scene tensor's window is
  // fixed in pixels, so an object at another size shows other features.
  int training_scale_steps = 1;
  double training_scale_ratio = 1.15;
  std::size_t min_votes = 3;          // smaller modes are no hypotheses
  double half_confidence_votes = 20;  // effective votes that give confidence 0.5
  // Each training view's canonical patch (view_interpolation.hpp): size, step
  // and blur are training options; a mode's (theta, phi), alpha, position and
  // scale are refined between the training views by appearance when
  // refine_views is set (false: the vote mode's labels).
  ViewPatchOptions patches;
  bool refine_views = true;
  // Near the pole (a mode's theta below pole_theta) the votes trade phi
  // against alpha (a phi change there is mostly an in-plane turn): the first
  // hypothesis's refinement then also starts from the views refine_phi_starts
  // phi steps either side of the mode's and from the two views of the mode's
  // row that correlate best with the query, and the result with the best
  // correlation wins (the foreshortening decides). Elsewhere, and for the
  // other hypotheses, it starts from the mode's view only.
  int refine_phi_starts = 2;
  double pole_theta = 15.0 * 3.14159265358979323846 / 180.0;
};

// Why the options cannot work ("" when they can).
std::string check_tensor_options(const TensorEstimatorOptions& options);

// The doublet's place in doublet space (see the header comment); swapped round
// it is doublet_descriptor(alpha2, alpha1, beta2, beta1).
using DoubletDescriptor = std::array<float, 6>;
DoubletDescriptor doublet_descriptor(double alpha1, double alpha2, double beta1, double beta2);
inline DoubletDescriptor doublet_descriptor(const features::TensorDoublet& d) {
  return doublet_descriptor(d.alpha1, d.alpha2, d.beta1, d.beta2);
}

// Mean-shift of the votes in (theta, phi, alpha + phi cos theta, u, v, log
// scale): the seed's axes, with alpha carried along phi as in pose_votes.hpp
// (the view at phi + d looks like the view at phi turned by d cos theta, so
// neighbouring views' votes for one pose agree), but theta and phi as they are
// rather than on the polar map, whose mean of votes spread along phi lies
// inside the arc (theta biased low by about a degree). The best `max_modes`
// modes (0: all), best first.
std::vector<PoseVoteMode> cluster_tensor_votes(const std::vector<PoseVote>& votes,
                                               const TensorEstimatorOptions& options, std::size_t max_modes = 0);

class TensorEstimator : public knowledge::TrainableEstimator {
 public:
  static constexpr const char* kName = "tensor";
  static constexpr std::uint32_t kVersion = 5;

  explicit TensorEstimator(std::string object, TensorEstimatorOptions options = {});

  std::string name() const override { return kName; }
  std::uint32_t database_version() const override { return kVersion; }
  void train(const std::vector<knowledge::LabelledView>& views) override;
  std::size_t trained_views() const override { return views_.size(); }
  void save(const std::filesystem::path& file) const override;
  void load(const std::filesystem::path& file) override;
  ObjectHypotheses estimate(const cv::Mat& image, const CameraModel& camera, std::size_t count = 5) const override;

  const TensorEstimatorOptions& options() const { return options_; }
  // Query-side options (matching, clustering); the feature and doublet options
  // of a trained database must stay as they were. Throws KnowledgeError.
  void set_options(const TensorEstimatorOptions& options);
  std::size_t prototype_count() const { return prototypes_.size(); }
  // The object's image radius at the training size (pixels): the median over
  // the training views of their doublet points' largest distance from the
  // reference point (object_image_radius).
  double object_radius() const { return object_radius_; }
  // Ranked by location (location_ranking.hpp), with the radius object_radius()
  // (at least min_separation), the modes within it of a better location's first
  // are kept and come after every location's first, so that several objects in
  // one image each get one among the first (seed fig. 4.10); off (the default),
  // they are dropped when within min_separation. A query-side setting, not saved.
  void set_rank_by_location(bool on) { rank_by_location_ = on; }
  bool ranks_by_location() const { return rank_by_location_; }

  // The votes of an image (before clustering), for experiments and tests.
  std::vector<PoseVote> votes(const cv::Mat& image) const;

 private:
  struct View {
    std::size_t id = 0;
    Pose cMo;
    VoteView vote;            // label, depth and focal length for cMo
    cv::Point2d reference;    // the reference point's pixel
    cv::Mat patch;            // canonical patch (view_interpolation.hpp), CV_32F
  };
  // A doublet of a training view, in float as it is saved (a loaded database
  // then matches exactly like the trained one).
  struct Prototype {
    std::uint32_t view = 0;
    float alpha1 = 0, alpha2 = 0, beta1 = 0, beta2 = 0;
    float x1 = 0, y1 = 0, x2 = 0, y2 = 0;  // first and second position, pixels
  };
  void build_index();
  // The mode refined between the training views by appearance (unchanged when
  // the refinement is refused); image: the query's grey image as float;
  // more_starts: also from the views
  // refine_phi_starts phi steps either side (the first hypothesis's).
  PoseVoteMode refine(const PoseVoteMode& mode, const cv::Mat& image, const CameraModel& camera,
                      bool more_starts) const;

  std::string object_;
  TensorEstimatorOptions options_;
  std::vector<View> views_;
  std::vector<VoteView> vote_views_;  // views_[i].vote, as mode_hypothesis takes them
  std::vector<Prototype> prototypes_;
  std::vector<ViewAppearance> appearances_;  // per view, from the patches
  KdTree index_;  // rows 2i (as trained) and 2i + 1 (swapped) for prototype i
  double object_radius_ = 0;
  bool rank_by_location_ = false;
};

}  // namespace visatec::pose
