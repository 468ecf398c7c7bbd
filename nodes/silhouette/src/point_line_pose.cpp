#include "visatec/silhouette/point_line_pose.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace visatec::silhouette {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

}  // namespace

RayPointPair ray_through(const Eigen::Vector3d& normalised_image_point, const Eigen::Vector3d& model_point) {
  return {normalised_image_point.normalized(), Eigen::Vector3d::Zero(), model_point, 1.0};
}

namespace {
bool measures_across(const RayPointPair& p) { return p.across.squaredNorm() > 0.0; }
double squared_distance(const RayPointPair& p, const Eigen::Vector3d& y) {
  if (measures_across(p)) {
    // y x n - m is the point's offset from the line turned by 90 deg about n.
    const double d = p.direction.cross(p.across).dot(y.cross(p.direction) - p.moment);
    return d * d;
  }
  return (y.cross(p.direction) - p.moment).squaredNorm();
}
}  // namespace

double point_line_distance(const RayPointPair& pair, const Pose& cMo) {
  return std::sqrt(squared_distance(pair, cMo.transform(pair.point)));
}

PointLineResult solve_point_line_pose(const std::vector<RayPointPair>& pairs, const Pose& start, int iterations,
                                      double tolerance) {
  PointLineResult result{start, 0, 0.0};
  Eigen::Isometry3d cMo = start.to_isometry();
  const auto rms_at = [&](const Eigen::Isometry3d& m) {
    double sum = 0.0, weights = 0.0;
    for (const auto& p : pairs) {
      sum += p.weight * squared_distance(p, m * p.point);
      weights += p.weight;
    }
    return weights > 0.0 ? std::sqrt(sum / weights) : 0.0;
  };
  if (pairs.size() < 3) {
    result.rms = rms_at(cMo);
    return result;
  }
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
    for (const auto& p : pairs) {
      const Eigen::Vector3d y = cMo * p.point;
      const Eigen::Vector3d residual = y.cross(p.direction) - p.moment;  // = -[n]x y - m
      const Eigen::Matrix3d n_cross = skew(p.direction);
      Eigen::Matrix<double, 3, 6> jacobian;
      jacobian.leftCols<3>() = n_cross * skew(y);  // d/d omega of -[n]x (omega x y)
      jacobian.rightCols<3>() = -n_cross;          // d/d v of -[n]x v
      if (measures_across(p)) {
        const Eigen::Vector3d component = p.direction.cross(p.across);
        const Eigen::Matrix<double, 1, 6> row = component.transpose() * jacobian;
        normal.noalias() += p.weight * row.transpose() * row;
        gradient.noalias() += p.weight * row.transpose() * component.dot(residual);
      } else {
        normal.noalias() += p.weight * jacobian.transpose() * jacobian;
        gradient.noalias() += p.weight * jacobian.transpose() * residual;
      }
    }
    const Eigen::Matrix<double, 6, 1> twist = normal.ldlt().solve(-gradient);
    if (!twist.allFinite()) break;
    const Eigen::Vector3d omega = twist.head<3>();
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    if (omega.norm() > 0.0) step.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
    step.translation() = twist.tail<3>();
    cMo = step * cMo;
    result.iterations = it + 1;
    if (twist.norm() < tolerance) break;
  }
  result.cMo = Pose::from_isometry(cMo);
  result.rms = rms_at(cMo);
  return result;
}

}  // namespace visatec::silhouette
