// Second-level features from S22 (seed 2.1.4, 2.1.5): rank measure, peaks of
// c2 * |S22|, the two lines of each peak and their crossing.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <opencv2/core.hpp>

#include "visatec/features/scene_tensor.hpp"

namespace visatec::features {
namespace {

const double kSqrt2 = std::sqrt(2.0);

// Symmetric 3x3 matrix from a vector in the compact basis (off-diagonals times sqrt 2).
Eigen::Matrix3d symmetric_from_compact(const Eigen::Matrix<double, 6, 1>& v) {
  Eigen::Matrix3d m;
  m << v(0), v(1) / kSqrt2, v(2) / kSqrt2, v(1) / kSqrt2, v(3), v(4) / kSqrt2, v(2) / kSqrt2, v(4) / kSqrt2, v(5);
  return m;
}
Eigen::Matrix<double, 6, 1> compact_from_symmetric(const Eigen::Matrix3d& m) {
  Eigen::Matrix<double, 6, 1> v;
  v << m(0, 0), kSqrt2 * m(0, 1), kSqrt2 * m(0, 2), m(1, 1), kSqrt2 * m(1, 2), m(2, 2);
  return v;
}

// The three largest singular values of the compact S22 (eigenvalues of M M^T).
Eigen::Vector3d top_singular_values(const CompactSceneTensor& m) {
  const CompactSceneTensor product = m * m.transpose();
  Eigen::SelfAdjointEigenSolver<CompactSceneTensor> solver(product, Eigen::EigenvaluesOnly);
  const auto& eigenvalues = solver.eigenvalues();  // increasing
  return {std::sqrt(std::max(0.0, eigenvalues(5))), std::sqrt(std::max(0.0, eigenvalues(4))),
          std::sqrt(std::max(0.0, eigenvalues(3)))};
}

// Crossing of the two lines; false when they are parallel.
bool crossing_of(const std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing) {
  const cv::Vec2d& n0 = lines[0].normal;
  const cv::Vec2d& n1 = lines[1].normal;
  const double determinant = n0[0] * n1[1] - n0[1] * n1[0];
  if (std::abs(determinant) < 1e-9) return false;
  crossing = cv::Point2d((lines[0].distance * n1[1] - lines[1].distance * n0[1]) / determinant,
                         (n0[0] * lines[1].distance - n1[0] * lines[0].distance) / determinant);
  return true;
}

// Given the lines (normal, distance), S20_i of each by least squares from
// S22 = [S20_1 S20_2][S02_1 S02_2]^T, then k, m and C of eq. 2.7, and the direction
// from the crossing toward the centre of gravity.
bool segments_from_tensor(const CompactSceneTensor& tensor, const SceneTensorWindow& window, cv::Point2d offset,
                          std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing) {
  if (!crossing_of(lines, crossing)) return false;
  Eigen::Matrix<double, 6, 2> s02;
  for (int n = 0; n < 2; ++n) {
    const cv::Vec2d& normal = lines[std::size_t(n)].normal;
    const double local_distance = lines[std::size_t(n)].distance - normal.dot(cv::Vec2d(offset.x, offset.y));
    const Eigen::Vector3d lh(-local_distance, window.l0 * normal[0], window.l0 * normal[1]);
    s02.col(n) = compact_from_symmetric(lh * lh.transpose());
  }
  const Eigen::Matrix<double, 6, 2> s20 = tensor * s02 * (s02.transpose() * s02).inverse();
  for (int n = 0; n < 2; ++n) {
    const Eigen::Matrix3d s = symmetric_from_compact(s20.col(n));
    const double k = s(0, 0) / (window.x0 * window.x0);
    if (!(k > 0.0)) return false;
    const Eigen::Vector2d m = s.block<2, 1>(1, 0) / (k * window.x0);
    const Eigen::Matrix2d covariance = s.block<2, 2>(1, 1) / k - m * m.transpose();
    SceneTensorLine& line = lines[std::size_t(n)];
    line.centre = offset + cv::Point2d(m(0), m(1));
    line.covariance = cv::Matx22d(covariance(0, 0), covariance(0, 1), covariance(1, 0), covariance(1, 1));
    line.weight = k;
    const cv::Vec2d along(-line.normal[1], line.normal[0]);
    const cv::Point2d towards = line.centre - crossing;
    line.direction = along.dot(cv::Vec2d(towards.x, towards.y)) >= 0.0 ? along : -along;
  }
  return true;
}

}  // namespace

double SceneTensorLine::direction_angle() const { return std::atan2(direction[1], direction[0]); }

double SceneTensorFeature::opening_angle() const {
  const double dot = lines[0].direction.dot(lines[1].direction);
  return std::acos(std::clamp(dot, -1.0, 1.0));
}

// Nordberg's decomposition of a rank-two S22 = sum_i S20_i (x) S02_i, S02_i = lH_i lH_i^T.
// The readings chosen here (the seed points to [50, 69] for them):
//  1. the S02 space of S22 is the span of its two leading right singular vectors B1, B2;
//  2. both lH_i are orthogonal to the common null vector n of that span, n = (l0, x)
//     up to scale with x the crossing (xH . lH = 0 for x0 = l0, eq. 2.3, rescaled);
//  3. the rank-one members of the span (det = 0 on the plane orthogonal to n) are lH_i lH_i^T;
//  4. S20_i follows by least squares from S22 = [S20_1 S20_2][S02_1 S02_2]^T, and k, m, C
//     from eq. 2.7.
bool extract_lines(const CompactSceneTensor& tensor, const SceneTensorWindow& window, cv::Point2d offset,
                   std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing) {
  Eigen::JacobiSVD<CompactSceneTensor> svd(tensor, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (!(svd.singularValues()(1) > 0.0)) return false;
  const Eigen::Matrix3d b1 = symmetric_from_compact(svd.matrixV().col(0));
  const Eigen::Matrix3d b2 = symmetric_from_compact(svd.matrixV().col(1));

  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> null_solver(b1 * b1 + b2 * b2);
  const Eigen::Matrix3d basis = null_solver.eigenvectors();  // column 0: n; columns 1, 2: its complement
  Eigen::Matrix<double, 3, 2> q = basis.rightCols<2>();
  const Eigen::Matrix2d p1 = q.transpose() * b1 * q, p2 = q.transpose() * b2 * q;

  // det(alpha p1 + beta p2) as a quadratic form in (alpha, beta).
  const double a = p1.determinant(), c = p2.determinant();
  const double b = p1(0, 0) * p2(1, 1) + p2(0, 0) * p1(1, 1) - 2.0 * p1(0, 1) * p2(0, 1);
  Eigen::Matrix2d form;
  form << a, 0.5 * b, 0.5 * b, c;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> form_solver(form);
  const double negative = form_solver.eigenvalues()(0), positive = form_solver.eigenvalues()(1);
  if (!(negative < 0.0 && positive > 0.0)) return false;  // no two distinct rank-one members: parallel lines
  const Eigen::Vector2d e_negative = form_solver.eigenvectors().col(0), e_positive = form_solver.eigenvectors().col(1);

  Eigen::Vector3d line_vectors[2];
  for (int n = 0; n < 2; ++n) {
    const Eigen::Vector2d ab = std::sqrt(positive) * e_negative + (n == 0 ? 1.0 : -1.0) * std::sqrt(-negative) * e_positive;
    const Eigen::Matrix2d member = ab(0) * p1 + ab(1) * p2;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> member_solver(member);
    const auto& values = member_solver.eigenvalues();
    const int strongest = std::abs(values(0)) > std::abs(values(1)) ? 0 : 1;
    line_vectors[n] = q * member_solver.eigenvectors().col(strongest);
  }

  // lH = s (-d, l0 n^): normal and signed distance in window coordinates.
  cv::Vec2d normals[2];
  double distances[2];
  for (int n = 0; n < 2; ++n) {
    const Eigen::Vector3d& l = line_vectors[n];
    const double length = std::hypot(l(1), l(2));
    if (!(length > 0.0)) return false;
    normals[n] = cv::Vec2d(l(1) / length, l(2) / length);
    distances[n] = -window.l0 * l(0) / length;
  }
  for (int n = 0; n < 2; ++n) {
    lines[std::size_t(n)].normal = normals[n];
    lines[std::size_t(n)].distance = distances[n] + normals[n].dot(cv::Vec2d(offset.x, offset.y));
  }
  return segments_from_tensor(tensor, window, offset, lines, crossing);
}

// Each line is refitted to the pixels near it whose
// tensor is dominated by its own normal, farther than a few pixels from the crossing.
bool refine_lines(const cv::Mat& orientation_tensor, const CompactSceneTensor& tensor,
                  const SceneTensorWindow& window, cv::Point2d offset, int iterations,
                  std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing) {
  if (!crossing_of(lines, crossing)) return false;
  const double reach = window.radius() + 4.0;  // pixels from the crossing
  const double band = 3.5;                     // pixels across the line
  for (int iteration = 0; iteration < iterations; ++iteration) {
    const double cosine = std::min(1.0, std::abs(lines[0].normal.dot(lines[1].normal)));
    const double angle = std::acos(cosine);  // between the lines, [0, pi/2]
    // The blurred edges of the two lines overlap within about 2.5 px of each other.
    const double exclusion = std::max(3.0, band / std::max(std::sin(angle), 0.1));
    // A pixel belongs to a line when its energy along that normal dominates: the
    // other line's normal carries cos^2(angle) of its energy.
    const double dominance = 0.5 * (1.0 + cosine * cosine);
    std::array<SceneTensorLine, 2> refined = lines;
    for (int n = 0; n < 2; ++n) {
      const SceneTensorLine& line = lines[std::size_t(n)];
      const cv::Vec2d along(-line.normal[1], line.normal[0]);
      double sum_w = 0, sx = 0, sy = 0, ta = 0, tb = 0, tc = 0;
      const int x_min = std::max(0, int(std::floor(crossing.x - reach))), x_max = std::min(orientation_tensor.cols - 1, int(std::ceil(crossing.x + reach)));
      const int y_min = std::max(0, int(std::floor(crossing.y - reach))), y_max = std::min(orientation_tensor.rows - 1, int(std::ceil(crossing.y + reach)));
      for (int y = y_min; y <= y_max; ++y)
        for (int x = x_min; x <= x_max; ++x) {
          const cv::Vec2d q(x - crossing.x, y - crossing.y);
          const double s = along.dot(q);
          if (std::abs(s) < exclusion || std::abs(s) > reach) continue;
          if (std::abs(line.normal.dot(cv::Vec2d(x, y)) - line.distance) > band) continue;
          const cv::Vec3f t = orientation_tensor.at<cv::Vec3f>(y, x);
          const double trace = double(t[0]) + double(t[2]);
          if (!(trace > 0.0)) continue;
          const double energy = line.normal[0] * line.normal[0] * t[0] + 2 * line.normal[0] * line.normal[1] * t[1] +
                                line.normal[1] * line.normal[1] * t[2];
          if (energy < dominance * trace) continue;
          sum_w += energy;
          sx += energy * x, sy += energy * y;
          ta += t[0], tb += t[1], tc += t[2];
        }
      if (!(sum_w > 0.0)) return false;
      const double mx = sx / sum_w, my = sy / sum_w;
      // The normal from the summed tensors (a positional fit of the pixels would be
      // biased by the grid sampling of a short, wide band); the offset from the
      // energy centroid (the edge energy is symmetric across a step edge).
      Eigen::Matrix2d summed;
      summed << ta, tb, tb, tc;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(summed);
      cv::Vec2d normal(solver.eigenvectors()(0, 1), solver.eigenvectors()(1, 1));  // dominant gradient
      if (normal.dot(line.normal) < 0) normal = -normal;
      refined[std::size_t(n)].normal = normal;
      refined[std::size_t(n)].distance = normal.dot(cv::Vec2d(mx, my));
    }
    cv::Point2d moved;
    if (!crossing_of(refined, moved)) return false;
    lines = refined;
    crossing = moved;
  }
  return segments_from_tensor(tensor, window, offset, lines, crossing);
}

SceneTensorFeatures detect_scene_tensor_features(const cv::Mat& image, const SceneTensorParams& params,
                                                 SceneTensorMaps* maps) {
  return detect_scene_tensor_features_from_tensor(orientation_tensor(image, params.orientation), params, maps);
}

SceneTensorFeatures detect_scene_tensor_features_from_tensor(const cv::Mat& tensor, const SceneTensorParams& params,
                                                             SceneTensorMaps* maps) {
  if (!(params.threshold >= 0.0 && params.threshold < 1.0))
    throw std::invalid_argument("detect_scene_tensor_features: threshold must be in [0, 1)");
  const SceneTensorMoments moments(tensor, params.window);
  const int rows = tensor.rows, cols = tensor.cols;
  constexpr int kCount = SceneTensorMoments::kCount;

  // Pass 1: |S22| everywhere (cheap); the eigen analysis only where it can matter.
  cv::Mat norm(rows, cols, CV_32F);
  std::vector<float> values(static_cast<std::size_t>(kCount));
  auto gather = [&](int x, int y) {
    for (int n = 0; n < kCount; ++n) values[std::size_t(n)] = moments.image(n).ptr<float>(y)[x];
    return moments.compact_from(values.data());
  };
  double max_norm = 0.0;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      const double value = gather(x, y).norm();
      norm.at<float>(y, x) = float(value);
      max_norm = std::max(max_norm, value);
    }

  cv::Mat rank(rows, cols, CV_32FC3, cv::Scalar::all(0));
  cv::Mat response(rows, cols, CV_32F, cv::Scalar::all(0));
  cv::Mat analysed(rows, cols, CV_8U, cv::Scalar::all(0));
  double max_response = 0.0;
  // Any pixel has response <= norm, so pixels with norm below threshold * max response
  // cannot pass the threshold: analyse the others, in two passes (the first bound
  // uses max norm, the second the response found).
  auto analyse = [&](double minimum_norm) {
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < cols; ++x) {
        const float n = norm.at<float>(y, x);
        if (analysed.at<uchar>(y, x) || n < minimum_norm || !(n > 0.0f)) continue;
        analysed.at<uchar>(y, x) = 1;
        const Eigen::Vector3d s = top_singular_values(gather(x, y));
        const RankMeasure c = rank_measure(s(0), s(1), s(2));
        rank.at<cv::Vec3f>(y, x) = cv::Vec3f(float(c.c1), float(c.c2), float(c.c3));
        const double r = c.c2 * n;
        response.at<float>(y, x) = float(r);
        max_response = std::max(max_response, r);
      }
  };
  analyse(params.threshold * max_norm);
  analyse(params.threshold * max_response);

  SceneTensorFeatures candidates;
  const double minimum_response = std::max(params.threshold * max_response, 1e-300);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      const float r = response.at<float>(y, x);
      if (r < minimum_response) continue;
      bool peak = true;
      for (int dy = -1; dy <= 1 && peak; ++dy)
        for (int dx = -1; dx <= 1 && peak; ++dx) {
          if (!dx && !dy) continue;
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= cols || yy >= rows) continue;
          const float other = response.at<float>(yy, xx);
          // Ties go to the first pixel in raster order.
          if (other > r || (other == r && (dy < 0 || (dy == 0 && dx < 0)))) peak = false;
        }
      if (!peak) continue;
      SceneTensorFeature feature;
      feature.peak = cv::Point(x, y);
      feature.response = r;
      feature.norm = norm.at<float>(y, x);
      const cv::Vec3f c = rank.at<cv::Vec3f>(y, x);
      feature.rank = {c[0], c[1], c[2]};
      const CompactSceneTensor s22 = gather(x, y);
      if (!extract_lines(s22, params.window, cv::Point2d(x, y), feature.lines, feature.position)) continue;
      if (params.refine_iterations > 0 &&
          !refine_lines(tensor, s22, params.window, cv::Point2d(x, y), params.refine_iterations, feature.lines,
                        feature.position))
        continue;
      const cv::Point2d shift = feature.position - cv::Point2d(x, y);
      if (std::hypot(shift.x, shift.y) > params.max_crossing_distance) continue;
      const double cosine = std::abs(feature.lines[0].normal.dot(feature.lines[1].normal));
      if (std::acos(std::min(1.0, cosine)) < params.min_line_angle) continue;
      candidates.push_back(feature);
    }

  std::sort(candidates.begin(), candidates.end(),
            [](const SceneTensorFeature& a, const SceneTensorFeature& b) { return a.response > b.response; });
  SceneTensorFeatures features;
  for (const SceneTensorFeature& candidate : candidates) {
    bool duplicate = false;
    for (const SceneTensorFeature& kept : features) {
      const cv::Point2d d = kept.position - candidate.position;
      if (std::hypot(d.x, d.y) < params.min_separation) duplicate = true;
    }
    if (duplicate) continue;
    features.push_back(candidate);
    if (params.max_features > 0 && int(features.size()) >= params.max_features) break;
  }
  if (maps) *maps = {rank, response, norm};
  return features;
}

}  // namespace visatec::features
