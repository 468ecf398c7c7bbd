#pragma once
// The contour-based pose step of seed 4.4.3 (Rosenhahn and Sommer): the rigid
// motion that brings model points onto their projection rays, minimising the
// point-line distances |(R X + t) x n - m| with the rays as Pluecker lines
// (unit direction n, moment m = p x n for a point p on the ray), linearised in
// twist coordinates (omega, v): R X + t ~ Y + omega x Y + v, Gauss-Newton on
// the 6 twist parameters.
#include <vector>

#include <Eigen/Core>

#include "visatec/engine/formats/pose.hpp"

namespace visatec::silhouette {

struct RayPointPair {
  Eigen::Vector3d direction;                          // unit, camera frame
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();   // zero for rays through the camera centre
  Eigen::Vector3d point;                              // model point, object frame
  double weight = 1.0;
  // When set (unit, orthogonal to direction): only the point-line distance's
  // component along it counts, the distance across an image outline whose
  // tangent plane through the camera has this normal. Matching a ray to the
  // nearest of a discrete set of silhouette points errs along the outline;
  // the component across it is what the image measures.
  Eigen::Vector3d across = Eigen::Vector3d::Zero();
};

// The Pluecker line through the camera centre and the normalised image point
// (x, y, 1).
RayPointPair ray_through(const Eigen::Vector3d& normalised_image_point, const Eigen::Vector3d& model_point);

struct PointLineResult {
  Pose cMo;
  int iterations = 0;
  double rms = 0.0;  // metres, the weighted root mean square point-line distance at the end
};

// Gauss-Newton from `start` (object in camera) until the twist update is below
// `tolerance` (radians + metres) or after `iterations`. Needs 3 pairs not on
// one ray; with fewer it returns the start.
PointLineResult solve_point_line_pose(const std::vector<RayPointPair>& pairs, const Pose& start, int iterations = 20,
                                      double tolerance = 1e-12);

// The point-line distance of one pair at pose cMo.
double point_line_distance(const RayPointPair& pair, const Pose& cMo);

}  // namespace visatec::silhouette
