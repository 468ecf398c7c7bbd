#include "visatec/pose/similarity_2d.hpp"

#include <cmath>

namespace visatec::pose {

cv::Point2d Similarity2D::apply(cv::Point2d p) const {
  const double c = scale * std::cos(angle), s = scale * std::sin(angle);
  return {translation.x + c * p.x - s * p.y, translation.y + s * p.x + c * p.y};
}

Similarity2D similarity_from_pairs(cv::Point2d p1, cv::Point2d p2, cv::Point2d q1, cv::Point2d q2) {
  Similarity2D out;
  const cv::Point2d dp = p2 - p1, dq = q2 - q1;
  const double lp = std::hypot(dp.x, dp.y);
  if (lp <= 0.0) {
    out.scale = 0.0;
    out.translation = q1;
    return out;
  }
  out.scale = std::hypot(dq.x, dq.y) / lp;
  out.angle = std::atan2(dp.x * dq.y - dp.y * dq.x, dp.x * dq.x + dp.y * dq.y);
  const cv::Point2d turned = Similarity2D{out.scale, out.angle, {0, 0}}.apply(p1);
  out.translation = q1 - turned;
  return out;
}

Similarity2D fit_similarity(const std::vector<std::pair<cv::Point2d, cv::Point2d>>& pairs, bool with_scale,
                            double* rms) {
  Similarity2D out;
  if (rms) *rms = 0.0;
  if (pairs.empty()) return out;
  cv::Point2d mp(0, 0), mq(0, 0);
  for (const auto& [p, q] : pairs) mp += p, mq += q;
  mp *= 1.0 / double(pairs.size());
  mq *= 1.0 / double(pairs.size());
  double dot = 0, cross = 0, spread = 0;
  for (const auto& [p, q] : pairs) {
    const cv::Point2d a = p - mp, b = q - mq;
    dot += a.x * b.x + a.y * b.y;
    cross += a.x * b.y - a.y * b.x;
    spread += a.dot(a);
  }
  if (pairs.size() > 1 && spread > 0) {
    out.angle = std::atan2(cross, dot);
    if (with_scale) out.scale = std::hypot(dot, cross) / spread;
  }
  out.translation = mq - Similarity2D{out.scale, out.angle, {0, 0}}.apply(mp);
  if (rms) {
    double squares = 0;
    for (const auto& [p, q] : pairs) {
      const cv::Point2d r = q - out.apply(p);
      squares += r.dot(r);
    }
    *rms = std::sqrt(squares / double(pairs.size()));
  }
  return out;
}

}  // namespace visatec::pose
