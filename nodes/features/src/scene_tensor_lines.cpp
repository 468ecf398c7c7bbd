// The two lines of a second-level feature (seed 2.1.5): Nordberg's decomposition of
// S22, the crossing, the segments (eq. 2.7), and the refit to the orientation tensor.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <opencv2/core.hpp>

#include "cpu_dispatch.hpp"
#include "scene_tensor_detail.hpp"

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
  // The leading right singular vectors: eigenvectors of M^T M (ascending eigenvalues),
  // several times cheaper than a full SVD and as accurate for the two largest.
  const Eigen::SelfAdjointEigenSolver<CompactSceneTensor> gram(tensor.transpose() * tensor);
  if (gram.info() != Eigen::Success || !(gram.eigenvalues()(4) > 0.0)) return false;
  const Eigen::Matrix3d b1 = symmetric_from_compact(gram.eigenvectors().col(5));
  const Eigen::Matrix3d b2 = symmetric_from_compact(gram.eigenvectors().col(4));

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
    const Eigen::Vector2d ab =
        std::sqrt(positive) * e_negative + (n == 0 ? 1.0 : -1.0) * std::sqrt(-negative) * e_positive;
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

namespace {

// Four doubles (GCC vector extension).
using Doubles = double __attribute__((vector_size(32)));

// refine_lines' band in the box [x_min, x_max] x [y_min, y_max]: the pixels farther
// than `exclusion` and closer than `reach` along the line from the crossing, within
// `band` across it, whose tensor energy along the normal dominates, add (energy,
// energy x, energy y, a, b, c) to `sums`. Per row only the columns that can be within
// the band (with a pixel of margin; the exact tests decide) are tested, four at a
// time, branch-free.
VISATEC_TARGET_CLONES void accumulate_band(
    const std::array<cv::Mat, 3>& planes, int x_min, int x_max, int y_min, int y_max, cv::Vec2d normal,
    double distance, cv::Vec2d along, cv::Point2d crossing, double exclusion, double reach, double band,
    double dominance, double sums[6]) {
  const int cols = planes[0].cols;
  Doubles total_w{}, total_x{}, total_y{}, total_a{}, total_b{}, total_c{};
  const double n0 = normal[0], n1 = normal[1];
  for (int y = y_min; y <= y_max; ++y) {
    double low = x_min, high = x_max;
    const double rest = distance - n1 * y;
    if (std::abs(n0) > 1e-12) {
      double a = (rest - band) / n0, b = (rest + band) / n0;
      if (a > b) std::swap(a, b);
      low = std::max(low, std::floor(a) - 1.0);
      high = std::min(high, std::ceil(b) + 1.0);
    } else if (std::abs(rest) > band + 1.0) {
      continue;
    }
    if (low > high) continue;
    const float* a_row = planes[0].ptr<float>(y);
    const float* b_row = planes[1].ptr<float>(y);
    const float* c_row = planes[2].ptr<float>(y);
    const double along_y = along[1] * (y - crossing.y), normal_y = n1 * y - distance;
    for (int x = int(low); x <= int(high); x += 4) {
      Doubles xs, a, b, c;
      for (int lane = 0; lane < 4; ++lane) {
        const int at = std::min(x + lane, cols - 1);  // lanes past `high` are masked below
        xs[lane] = double(x + lane);
        a[lane] = a_row[at];
        b[lane] = b_row[at];
        c[lane] = c_row[at];
      }
      const Doubles s = along[0] * (xs - crossing.x) + along_y;
      const Doubles across = n0 * xs + normal_y;
      const Doubles abs_s = s < 0.0 ? -s : s;
      const Doubles abs_across = across < 0.0 ? -across : across;
      const Doubles trace = a + c;
      const Doubles energy = n0 * n0 * a + 2 * n0 * n1 * b + n1 * n1 * c;
      const auto valid = (abs_s >= exclusion) & (abs_s <= reach) & (abs_across <= band) & (trace > 0.0) &
                         (energy >= dominance * trace) & (xs <= high);
      const Doubles zero{};
      const Doubles w = valid ? energy : zero;
      total_w += w;
      total_x += w * xs;
      total_y += w * double(y);
      total_a += valid ? a : zero;
      total_b += valid ? b : zero;
      total_c += valid ? c : zero;
    }
  }
  const Doubles* totals[6] = {&total_w, &total_x, &total_y, &total_a, &total_b, &total_c};
  for (int k = 0; k < 6; ++k) sums[k] += ((*totals[k])[0] + (*totals[k])[1]) + ((*totals[k])[2] + (*totals[k])[3]);
}

}  // namespace

// refine_lines on the tensor's three planes (a, b, c).
bool detail::refine_lines_on_planes(const std::array<cv::Mat, 3>& planes, const CompactSceneTensor& tensor,
                            const SceneTensorWindow& window, cv::Point2d offset, int iterations,
                            std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing) {
  if (!crossing_of(lines, crossing)) return false;
  const int rows = planes[0].rows, cols = planes[0].cols;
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
      double sums[6] = {};  // energy, energy x, energy y, a, b, c of the line's pixels
      const int x_min = std::max(0, int(std::floor(crossing.x - reach))),
                x_max = std::min(cols - 1, int(std::ceil(crossing.x + reach)));
      const int y_min = std::max(0, int(std::floor(crossing.y - reach))),
                y_max = std::min(rows - 1, int(std::ceil(crossing.y + reach)));
      accumulate_band(planes, x_min, x_max, y_min, y_max, line.normal, line.distance, along, crossing, exclusion,
                      reach, band, dominance, sums);
      const double sum_w = sums[0], sx = sums[1], sy = sums[2], ta = sums[3], tb = sums[4], tc = sums[5];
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

// Each line is refitted to the pixels near it whose
// tensor is dominated by its own normal, farther than a few pixels from the crossing.
bool refine_lines(const cv::Mat& orientation_tensor, const CompactSceneTensor& tensor, const SceneTensorWindow& window,
                  cv::Point2d offset, int iterations, std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing) {
  if (orientation_tensor.empty() || orientation_tensor.type() != CV_32FC3)
    throw std::invalid_argument("refine_lines: the orientation tensor must be a non-empty CV_32FC3 image");
  std::array<cv::Mat, 3> planes;
  cv::split(orientation_tensor, planes.data());
  return detail::refine_lines_on_planes(planes, tensor, window, offset, iterations, lines, crossing);
}

}  // namespace visatec::features
