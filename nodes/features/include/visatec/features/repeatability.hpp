#pragma once
// Repeatability of interest point detectors (Schmid, Mohr & Bauckhage 2000,
// the method the seed's 2.8.1 follows): transform an image by a known
// homography, detect on both, map the reference points into the transformed
// image and count those that a detection there repeats within epsilon pixels.
//
// Reading of the seed's test: the rate is repeated / min(n_reference,
// n_transformed), both counted in the common region only (points whose
// counterpart falls inside the other image, away from its border, so the
// border of the warped image's black fill does not count); matching is
// one-to-one, nearest pairs first, so one detection cannot repeat two points.
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/keypoints.hpp"

namespace visatec::features {

// The seed's three transformations, composed as rotation, then scale, then view.
struct ViewChange {
  double rotation = 0.0;    // radians about the image centre, from +x toward +y
  double scale = 1.0;       // about the image centre
  double view_angle = 0.0;  // radians: the image plane turned about the vertical axis through its centre (seed note 9)
};

// The homography taking reference pixels to transformed pixels (same image
// size). The view is a pinhole camera at distance `focal` (pixels; <= 0: the
// image width) looking at the turned plane: in centred coordinates
// x' = X cos a / (1 + X sin a / f), y' = Y / (1 + X sin a / f).
cv::Matx33d view_change_homography(cv::Size size, const ViewChange& change, double focal = 0.0);

cv::Point2d apply_homography(const cv::Matx33d& homography, cv::Point2d point);

// `image` warped by `homography` into an image of `size` (bilinear, black outside).
cv::Mat warp_image(const cv::Mat& image, const cv::Matx33d& homography, cv::Size size);

struct RepeatabilityCount {
  int reference = 0;    // reference points in the common region
  int transformed = 0;  // transformed-image points in the common region
  int repeated = 0;     // one-to-one pairs within epsilon
  // repeated / min(reference, transformed), in [0, 1]; 0 when either is empty.
  double rate() const;
};

// `homography` maps reference pixels to transformed pixels. Points within
// `border` pixels of either image's edge (directly or after mapping) are
// outside the common region.
RepeatabilityCount count_repeated(const Keypoints& reference, cv::Size reference_size, const Keypoints& transformed,
                                  cv::Size transformed_size, const cv::Matx33d& homography, double epsilon,
                                  double border = 8.0);

// A detector under test: a name for the plots and a function from a grey
// CV_64F image in [0, 1] to keypoints.
struct RepeatabilityDetector {
  std::string name;
  std::function<Keypoints(const cv::Mat&)> detect;
};

struct RepeatabilityRow {
  std::string image;           // a label
  std::string transformation;  // "scale", "rotation", "view" or a pair name
  double parameter = 0.0;      // scale factor, or degrees
  std::string detector;
  double epsilon = 0.0;
  RepeatabilityCount count;
};

// Sweeps one transformation over `parameters` (scale factors, or degrees for
// "rotation" and "view"): every detector on the reference and on each
// transformed image, every epsilon. The reference detections are computed once.
std::vector<RepeatabilityRow> repeatability_sweep(const std::string& image_name, const cv::Mat& grey,
                                                  const std::string& transformation,
                                                  const std::vector<double>& parameters,
                                                  const std::vector<RepeatabilityDetector>& detectors,
                                                  const std::vector<double>& epsilons);

// One image pair with a known homography (e.g. graf1 -> graf3 with H1to3p).
std::vector<RepeatabilityRow> repeatability_pair(const std::string& pair_name, const cv::Mat& reference_grey,
                                                 const cv::Mat& transformed_grey, const cv::Matx33d& homography,
                                                 const std::vector<RepeatabilityDetector>& detectors,
                                                 const std::vector<double>& epsilons);

}  // namespace visatec::features
