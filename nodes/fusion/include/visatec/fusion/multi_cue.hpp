#pragma once
// Multi-cue integration between algorithms (seed 4.5.2): the hypotheses of
// every estimator go into one six-dimensional vote space, weighted by their
// confidences, and the confidence-weighted mean-shift of the cluster library
// picks the fused estimates, so two similar second choices beat one lone first
// choice (fig. 4.20), and the result is a weighted robust mean of the cues in
// the winning cluster (fig. 4.18).
//
// The space. The seed votes in (theta, phi, alpha, x, y, scale); theta, phi and
// alpha are singular at the pole of the half-sphere (theta = 0), where phi and
// alpha turn the same way, and every estimator starts near that pole. So the
// cues are clustered in a chart of the pose cMo without that singularity: the
// image position (u, v) of the object's reference point in pixels, its depth in
// metres, and the rotation as the tangent vector log(R_ref^T R) at the
// rotation R_ref of the heaviest cue (a rotation vector, radians). Near R_ref,
// where the cues of one cluster are, distances in this chart are the angles
// between the rotations. Each object is clustered on its own.
//
// Confidence. A fused hypothesis's confidence is its mode's confidence (the
// kernel-weighted sum of the confidences times the cue weights of its members,
// cluster/mean_shift.hpp) divided by a reference weight: by default the summed
// weight of all cues, so 1 when every cue put a hypothesis of confidence 1
// exactly there and a cue that failed (no hypothesis, or one elsewhere) lowers
// it by its share. Over views (pose_history.hpp) the reference is the weight
// of the current view's cues alone: past views that agree raise the
// confidence, past views that saw nothing do not hold a newly seen object
// down. Clamped to [0, 1].
#include <cstddef>
#include <string>
#include <vector>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"

namespace visatec::fusion {

inline constexpr const char* kMultiCueAlgorithm = "multi_cue";

// One input of the integration: the hypotheses of one estimator on one view,
// with a weight on their confidences (1 for the view at hand; an older view's
// forget weight, pose_history.hpp).
struct Cue {
  ObjectHypotheses hypotheses;
  double weight = 1.0;
};

struct MultiCueOptions {
  double position_bandwidth = 8.0;     // pixels, along u and v
  double depth_bandwidth = 0.03;       // metres
  double rotation_bandwidth = 0.0873;  // radians (5 deg), along each axis of the rotation's tangent space
  double minimum_confidence = 0.0;     // cue hypotheses below it are left out
  std::size_t hypotheses = 5;          // fused hypotheses returned, best first
};

// Why the options cannot fuse ("" when they can); `which` receives the field.
std::string check_multi_cue_options(const MultiCueOptions& options, std::string* which = nullptr);

// The fused hypotheses, best first: algorithm kMultiCueAlgorithm, cMo the
// mode, the view labels (theta, phi, alpha, u, v) recomputed from that cMo with
// `camera` (knowledge/view_coordinates.hpp), scale the members' weighted mean.
// `reference_weight`: what a confidence of 1 weighs; 0: the sum of the cues'
// weights. Throws std::invalid_argument for options check_multi_cue_options
// refuses or a negative or non-finite weight.
ObjectHypotheses integrate_cues(const std::vector<Cue>& cues, const CameraModel& camera,
                                const MultiCueOptions& options = {}, double reference_weight = 0.0);

// State 4 (seed 4.5.2): the 2D algorithm measures only the rotation in the
// image plane and the image position; they are extended to six dimensions with
// the best 3D estimate. The result has the 2D hypothesis's alpha, u and v (of
// its cMo), the 3D one's theta, phi and depth, and the 2D one's confidence.
ObjectHypothesis extend_in_plane(const ObjectHypothesis& in_plane, const ObjectHypothesis& best_3d,
                                 const CameraModel& camera);

// One view's estimates as cues are made of them: the 3D estimators'
// hypotheses as given, then, when `in_plane` has hypotheses and some 3D
// estimator has one, the 2D algorithm's extended (extend_in_plane) with the
// most confident first 3D hypothesis.
std::vector<ObjectHypotheses> with_in_plane(std::vector<ObjectHypotheses> estimates_3d, const ObjectHypotheses* in_plane,
                                            const CameraModel& camera);

}  // namespace visatec::fusion
