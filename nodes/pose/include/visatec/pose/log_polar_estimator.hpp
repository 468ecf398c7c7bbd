#pragma once
// The log-polar pose estimator (seed 4.3, feature of 2.3). Training stores,
// for every Harris point of every training view, its log-polar patch (the
// grey image resampled on a log-polar grid with cubic interpolation), a
// descriptor from the patch's Fourier magnitude, the view's pose labels and
// the point's position. A query samples the same patches; the descriptor is
// invariant to rotation (a circular shift along the patch's angle axis) and
// roughly to scale (a shift along log-radius), so its k nearest prototypes by
// correlation are found among all views at once (one matrix product over the
// database: the index). The modified circular correlation of the query patch
// with each neighbour's patch (features::LogPolarSampler::rotation_scale)
// gives the in-plane rotation and the scale; with the prototype's position
// relative to its view's reference point these give a vote in the
// six-dimensional space (theta, phi, alpha, u, v, log scale), whose mean-shift
// modes are the hypotheses (pose_votes.hpp). A mode's scale is
// then refined by a similarity fit of its dominant view's matched points. The
// hypotheses are ranked by confidence or, with set_rank_by_location, by
// location (location_ranking.hpp: several objects in one image each get one
// among the first).
//
// Descriptor: the square roots of the magnitudes at the lowest
// radial_frequencies x (2 angular_frequencies - 1) frequencies (the magnitude
// of a real patch is point-symmetric, so half of the spectrum says all), the DC
// term left out, zero mean and unit norm: the dot product of two is their
// correlation coefficient. The square root evens out the low frequencies'
// dominance.
//
// Confidence in [0, 1]: the fraction of the query's Harris points that voted
// for the mode, times 1 - exp(-support / 5) with support the mode's effective
// number of votes (mean-shift confidence), so that a few chance agreements in
// an image with few points stay low.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "visatec/features/harris.hpp"
#include "visatec/features/log_polar_patch.hpp"
#include "visatec/knowledge/trainable_estimator.hpp"
#include "visatec/pose/pose_votes.hpp"

namespace visatec::pose {

struct LogPolarEstimatorOptions {
  features::HarrisOptions harris = [] {
    features::HarrisOptions h;
    h.threshold = 0.003;  // the socket fills a small part of a 320x240 view: every corner counts
    h.nms_radius = 2;
    h.max_keypoints = 80;
    return h;
  }();
  features::LogPolarGrid grid{16, 32, 1.5, 12.0};
  int radial_frequencies = 6;   // descriptor rows 0..radial_frequencies-1
  int angular_frequencies = 9;  // descriptor columns -(n-1)..(n-1)
  int neighbours = 5;           // k of the k nearest prototypes
  double min_correlation = 0.6; // neighbours below this cast no vote
  PoseVoteBandwidths bandwidths = [] {
    PoseVoteBandwidths b;
    b.direction = 16.0 * 3.14159265358979323846 / 180.0;
    return b;
  }();
  double view_power = 3;        // theta and phi between the voting views (cluster_pose_votes)
  int min_votes = 3;            // a hypothesis needs this many votes
  double inlier_distance = 3.0; // pixels, of the similarity fit that refines the scale
};

// The log-polar descriptor of a patch's magnitude (see above), `options`' size.
Eigen::VectorXf log_polar_descriptor(const cv::Mat& magnitude, const LogPolarEstimatorOptions& options);

// A patch (spectrum, no magnitude) from stored samples (CV_32F or CV_64F,
// radial x angular): the prototypes keep only their samples.
features::LogPolarPatch log_polar_patch_from_samples(const cv::Mat& samples);

class LogPolarEstimator : public knowledge::TrainableEstimator {
 public:
  static constexpr const char* kName = "log_polar";
  static constexpr std::uint32_t kVersion = 2;

  explicit LogPolarEstimator(std::string object, LogPolarEstimatorOptions options = {});
  ~LogPolarEstimator() override;

  std::string name() const override { return kName; }
  std::uint32_t database_version() const override { return kVersion; }
  void train(const std::vector<knowledge::LabelledView>& views) override;
  // Every view trained, those at the pole beyond the first included.
  std::size_t trained_views() const override { return views_.size() + pole_duplicates_; }
  void save(const std::filesystem::path& file) const override;
  void load(const std::filesystem::path& file) override;
  ObjectHypotheses estimate(const cv::Mat& image, const CameraModel& camera, std::size_t count = 5) const override;

  const LogPolarEstimatorOptions& options() const { return options_; }
  std::size_t prototypes() const { return positions_.size(); }
  // The object's image radius at the training size (pixels): the median over
  // the training views of their Harris points' largest distance from the
  // reference point (object_image_radius).
  double object_radius() const { return object_radius_; }
  // Whether the hypotheses are eight modes a hypothesis ranked by location with
  // object_radius() (location_ranking.hpp: several objects in one image each
  // get one among the first) rather than the best modes by confidence (the
  // default). A query-side setting, not saved.
  void set_rank_by_location(bool on) { rank_by_location_ = on; }
  bool ranks_by_location() const { return rank_by_location_; }

  // The features alone (Harris points and their patches), for benchmarks.
  features::LogPolarPatches query_features(const cv::Mat& image) const;

 private:
  // The scale of a mode by a least-squares similarity fit of its
  // dominant view's matched points (their patches cannot tell the scale: a
  // corner looks alike at every scale), taken when at least three points fit
  // within inlier_distance and their residual is less than half that of the
  // best fit at the votes' scale (a fit of a few close points is noisier than
  // the votes when those are right).
  void measure_object();  // object_radius_ from the prototypes
  void refine_scale(PoseVoteMode& mode, const std::vector<PoseVote>& votes, const std::vector<std::uint32_t>& voters,
                    const features::LogPolarPatches& query) const;

  struct View {
    std::size_t id = 0;
    VoteView vote;
    cv::Point2d reference;  // the reference point's pixel in the training view
  };
  using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  std::string object_;
  LogPolarEstimatorOptions options_;
  std::unique_ptr<features::LogPolarSampler> sampler_;
  std::vector<View> views_;
  std::size_t pole_duplicates_ = 0;  // views at theta = 0 beyond the first, not stored
  // One row per prototype.
  RowMatrix descriptors_;
  RowMatrix samples_;                    // the log-polar patch, row-major radial x angular
  std::vector<cv::Point2d> positions_;   // the Harris point
  std::vector<std::uint32_t> view_of_;   // index into views_
  double object_radius_ = 0;
  bool rank_by_location_ = false;
};

}  // namespace visatec::pose
