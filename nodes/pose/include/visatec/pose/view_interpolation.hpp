#pragma once
// Sub-grid view interpolation: the refinement of a vote mode's (theta, phi)
// between the training views by appearance (a parametric appearance model,
// Murase and Nayar 1995, linearised around one training view).
//
// Every training view keeps a canonical patch: its grey image blurred and
// sampled on a square grid around the object's reference point. From the
// patches of its grid neighbours (the views at the next theta and phi, each
// turned into the view's frame by the twist of their relative rotation about the
// optical axis) the view gets the derivatives of its appearance along theta and
// phi. Turned that way, the phi derivative is the foreshortening of a phi change
// alone, not the in-plane turn that goes with it near the pole, so an in-plane
// rotation of the query and a change of phi are told apart by the image.
//
// A query seen like view c, turned, moved and scaled by a similarity, is
// modelled as
//   query(similarity(d)) = (1 + g) P_c(d; a, b) + o,
//   P_c(d; a, b) = P_c + a P_theta + a^2 / 2 P_theta,theta + b P_phi + b^2 / 2 P_phi,phi + a b P_theta,phi
// (the appearance's second-order Taylor series, its derivatives from the
// neighbouring views)
// over the patch's object pixels; Gauss-Newton solves the similarity's
// correction, the view offsets (a, b) in radians and the brightness gain and
// offset (g, o) together, so the alignment does not leak into the pose.
#include <vector>

#include <opencv2/core/mat.hpp>

#include "visatec/engine/formats/pose.hpp"
#include "visatec/knowledge/view_grid.hpp"

namespace visatec::pose {

struct ViewPatchOptions {
  int size = 64;         // samples a side
  double step = 2.5;     // view pixels between samples
  double blur = 6.0;     // Gaussian sigma before sampling, view pixels
  int iterations = 8;    // Gauss-Newton steps
  // A refinement further than this many grid steps from its view, or whose
  // model explains the query with a correlation below min_correlation, is
  // refused (the caller keeps the vote mode's labels).
  double max_offset = 1.0;
  double min_correlation = 0.9;
};

// The image (grey, 8 bit or float) as float, blurred with sigma.
cv::Mat blurred_patch_source(const cv::Mat& grey, double sigma);

// The float image with its square of half-width radius around centre blurred
// with sigma (the rest as it is): a query's source for one hypothesis, blurred
// at the training blur times the hypothesis's scale.
cv::Mat blurred_around(const cv::Mat& image, cv::Point2d centre, double radius, double sigma);

// The canonical grid sampled in `source` (blurred_patch_source): the sample at
// grid offset d (view pixels, d = step * (i - (size - 1) / 2, ...)) is read at
// centre + scale * R(angle) d (R turns image x toward y, as Similarity2D).
cv::Mat sample_patch(const cv::Mat& source, cv::Point2d centre, double angle, double scale,
                     const ViewPatchOptions& options);

// A training view as the interpolation needs it.
struct PatchView {
  knowledge::ViewLabel label;
  Pose cMo;
  cv::Mat patch;  // CV_32F size x size, sample_patch of the view at its reference point
};

// A view's appearance and its derivatives (per radian) along theta and phi;
// a derivative without neighbours on that axis (or phi at the pole) is empty,
// the second derivative needs a neighbour on each side (the parabola through
// the three views), else the first is the one-sided difference.
struct ViewAppearance {
  cv::Mat patch, d_theta, d_phi, d2_theta, d2_phi, weight;  // CV_32F; weight: the object's samples (dilated), within the disc
  cv::Mat d_theta_phi;  // the mixed derivative, from the four corner views (empty without them)
  double theta_step = 0, phi_step = 0;    // the grid spacing the derivatives were taken over (radians)
};

// The twist of view b against view a: the angle about a's optical axis by which
// b's image is turned into a's (R(twist) in image coordinates).
double view_twist(const Pose& a_cMo, const Pose& b_cMo);

// Appearances of all views from their patches and their grid neighbours: views
// of the same roll and distance at the same phi (theta neighbours) or the same
// theta (phi neighbours), the nearest on each side within max_gap radians.
std::vector<ViewAppearance> view_appearances(const std::vector<PatchView>& views, const ViewPatchOptions& options,
                                             double max_gap = 0.36);

// The similarity placing the view in the query: its reference point at pixel
// (u, v), turned by alpha, `scale` times its size.
struct PatchAlignment {
  double u = 0, v = 0, alpha = 0, scale = 1;
};

struct ViewInterpolation {
  bool accepted = false;       // converged, within max_offset, correlation high enough
  double d_theta = 0, d_phi = 0;  // radians from the view's labels
  PatchAlignment alignment;       // refined
  double correlation = 0;         // of the model with the query over the weighted samples
};

// The refinement of a query (source: blurred_patch_source of the query image)
// around one training view's appearance, from a start alignment.
ViewInterpolation interpolate_view(const cv::Mat& source, const ViewAppearance& view, PatchAlignment start,
                                   const ViewPatchOptions& options);

// The correlation of the query, sampled at `alignment`, with the view's patch
// over its weighted samples (no refinement): a cheap screen of start views.
double patch_correlation(const cv::Mat& source, const ViewAppearance& view, PatchAlignment alignment,
                         const ViewPatchOptions& options);

}  // namespace visatec::pose
