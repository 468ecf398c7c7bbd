#pragma once
// The image similarity of seed eq. 4.10, pq = t + s R pp: scale s, rotation R by
// angle (image x toward y) and translation t taking prototype points pp to query
// points pq. One pair of points fixes its four degrees of freedom (a doublet).
#include <utility>
#include <vector>

#include <opencv2/core/types.hpp>

namespace visatec::pose {

struct Similarity2D {
  double scale = 1.0;
  double angle = 0.0;  // radians, (-pi, pi]
  cv::Point2d translation;

  cv::Point2d apply(cv::Point2d p) const;
};

// The similarity taking p1 to q1 and p2 to q2. Scale 0 (and the identity's
// angle) when p1 == p2.
Similarity2D similarity_from_pairs(cv::Point2d p1, cv::Point2d p2, cv::Point2d q1, cv::Point2d q2);

// The least-squares similarity over pairs (p, q) (Umeyama 1991 in the plane),
// or with with_scale false the rigid motion (scale 1); `rms` receives the
// residual's root mean square. Fewer than two pairs: the translation of the
// one pair (or the identity).
Similarity2D fit_similarity(const std::vector<std::pair<cv::Point2d, cv::Point2d>>& pairs, bool with_scale,
                            double* rms = nullptr);

}  // namespace visatec::pose
