#include "visatec/silhouette/model_silhouette.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace visatec::silhouette {
namespace {

// One grid seen by the camera: its points in the camera frame, their
// projections, and each quad's facing: quad (i, j) spans azimuths i, i+1 and
// polars j, j+1; +1 faces the camera, -1 faces away, 0 has a corner behind it.
struct ProjectedGrid {
  const SurfaceGrid* grid;
  std::vector<Eigen::Vector3d> in_camera;
  std::vector<cv::Point2d> projected;
  std::vector<signed char> facing;

  // i within [0, azimuths]: the last is the first again (no division: this
  // runs for every quad of every extraction).
  std::size_t at(int i, int j) const {
    const int n1 = grid->azimuths();
    return std::size_t(j) * n1 + std::size_t(i == n1 ? 0 : i);
  }
};

// std::lround without the library call (it runs for every vertex and edge
// sample): x - trunc(x) is exact, so ties go away from zero as there.
long rounded(double x) {
  if (!(std::abs(x) < 4e18)) return std::lround(x);
  const long whole = long(x);
  const double fraction = x - double(whole);
  return whole + (fraction >= 0.5) - (fraction <= -0.5);
}

// Whether filling the quad with these corners (pixels << kShift) could still
// change `mask`: cv::fillConvexPoly draws a quad's edges and the spans
// between them only within the box of its corners rounded to pixels, so a
// quad whose box is already set all over (or lies outside the image) adds
// nothing to the union.
constexpr int kShift = 4;  // sub-pixel vertices for fillConvexPoly
bool adds_to(const cv::Mat& mask, const cv::Point* corners, cv::Rect& box) {
  constexpr int kHalf = 1 << (kShift - 1);
  int x0 = (corners[0].x + kHalf) >> kShift, x1 = x0, y0 = (corners[0].y + kHalf) >> kShift, y1 = y0;
  for (int k = 1; k < 4; ++k) {
    const int x = (corners[k].x + kHalf) >> kShift, y = (corners[k].y + kHalf) >> kShift;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, mask.cols - 1), y1 = std::min(y1, mask.rows - 1);
  box = x0 <= x1 && y0 <= y1 ? cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) : cv::Rect();
  for (int y = y0; y <= y1; ++y) {
    const uchar* row = mask.ptr<uchar>(y);
    for (int x = x0; x <= x1; ++x)
      if (!row[x]) return true;
  }
  return false;
}

// Whether every corner (pixels << kShift) lies in the image and rounds to a
// pixel of it: fillConvexPoly then clips none of its edges.
bool inside_image(const cv::Mat& mask, const cv::Point* corners) {
  constexpr int kHalf = 1 << (kShift - 1);
  for (int k = 0; k < 4; ++k) {
    if (corners[k].x < 0 || corners[k].y < 0) return false;
    const int x = (corners[k].x + kHalf) >> kShift, y = (corners[k].y + kHalf) >> kShift;
    if (x >= mask.cols || y >= mask.rows) return false;
  }
  return true;
}

// Projects the grid and fills its front-facing quads into `mask`, `drawn`
// grown to hold every pixel set. The mask is
// the union of the quads, whatever their order: first every quad with even
// indices, whose corners are all the grid's vertices, then those with one odd
// index, then the rest; most of the later ones lie on pixels set already and
// are skipped (adds_to). A quad within one row or column of pixels is the
// row or column from its first to its last corner: set without
// fillConvexPoly (which sets the pixels of its edges, a closed path through
// its corners, and the spans between them, all within its box).
ProjectedGrid project_and_fill(const SurfaceGrid& surface, const CameraModel& camera, const Eigen::Matrix3d& r,
                               const Eigen::Vector3d& t, cv::Mat& mask, cv::Rect& drawn) {
  const int n1 = surface.azimuths(), n2 = surface.polars();
  ProjectedGrid g{&surface, std::vector<Eigen::Vector3d>(std::size_t(n1) * n2),
                  std::vector<cv::Point2d>(std::size_t(n1) * n2), std::vector<signed char>(std::size_t(n1) * (n2 - 1), 0)};
  std::vector<char> in_front(g.in_camera.size());
  const double fx = camera.fx(), fy = camera.fy(), cx = camera.cx(), cy = camera.cy();
  for (int j = 0; j < n2; ++j)
    for (int i = 0; i < n1; ++i) {
      const std::size_t k = std::size_t(j) * n1 + i;
      g.in_camera[k] = r * surface.point(i, j) + t;
      const Eigen::Vector3d& p = g.in_camera[k];
      in_front[k] = p.z() > 1e-6;
      if (in_front[k]) g.projected[k] = {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};  // CameraModel::project
    }
  // Each vertex in fillConvexPoly's sub-pixel units, rounded once for the quads around it.
  std::vector<cv::Point> vertex(g.in_camera.size());
  for (std::size_t k = 0; k < vertex.size(); ++k)
    if (in_front[k])
      vertex[k] =
          cv::Point(int(rounded(g.projected[k].x * (1 << kShift))), int(rounded(g.projected[k].y * (1 << kShift))));
  std::vector<cv::Point> corners_of(std::size_t(n1) * (n2 - 1) * 4);
  for (int j = 0; j + 1 < n2; ++j)
    for (int i = 0; i < n1; ++i) {
      const std::size_t c[4] = {g.at(i, j), g.at(i + 1, j), g.at(i + 1, j + 1), g.at(i, j + 1)};
      if (!(in_front[c[0]] && in_front[c[1]] && in_front[c[2]] && in_front[c[3]])) continue;
      // Outward normal: d(phi2) x d(phi1), from the diagonals.
      const Eigen::Vector3d normal =
          (g.in_camera[c[3]] - g.in_camera[c[1]]).cross(g.in_camera[c[2]] - g.in_camera[c[0]]);
      const Eigen::Vector3d centre =
          0.25 * (g.in_camera[c[0]] + g.in_camera[c[1]] + g.in_camera[c[2]] + g.in_camera[c[3]]);
      const bool front = normal.dot(centre) < 0.0;
      const std::size_t q = std::size_t(j) * n1 + i;
      g.facing[q] = front ? 1 : -1;
      if (!front) continue;
      for (int k = 0; k < 4; ++k) corners_of[4 * q + k] = vertex[c[k]];
    }
  for (int pass = 0; pass < 3; ++pass)
    for (int j = 0; j + 1 < n2; ++j)
      for (int i = 0; i < n1; ++i) {
        const std::size_t q = std::size_t(j) * n1 + i;
        if (g.facing[q] != 1 || (i % 2) + (j % 2) != pass) continue;
        const cv::Point* corners = &corners_of[4 * q];
        cv::Rect box;
        if (!adds_to(mask, corners, box)) continue;
        if ((box.width == 1 || box.height == 1) && inside_image(mask, corners)) {
          for (int y = box.y; y < box.y + box.height; ++y)
            std::fill_n(mask.ptr<uchar>(y) + box.x, box.width, uchar(255));
        } else
          cv::fillConvexPoly(mask, corners, 4, cv::Scalar(255), cv::LINE_8, kShift);
        drawn = drawn.empty() ? box : drawn | box;
      }
  return g;
}

}  // namespace

ModelSilhouette extract_silhouette(const std::vector<SurfaceGrid>& surfaces, const CameraModel& camera,
                                   const Pose& cMo) {
  const Eigen::Matrix3d r = cMo.rotation_matrix();
  const Eigen::Vector3d t = cMo.translation;
  ModelSilhouette out;
  out.mask = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  std::vector<ProjectedGrid> grids;
  cv::Rect drawn;
  for (const SurfaceGrid& surface : surfaces) grids.push_back(project_and_fill(surface, camera, r, t, out.mask, drawn));

  // The outline band of all parts together: within 2 pixels inside and 1
  // outside the mask's edge, computed around the drawn pixels only (3 pixels
  // beyond them, the 5x5 erosion's reach from the band: the same as over the
  // whole image, which is 0 further out).
  cv::Mat band;
  cv::Rect around;
  if (!drawn.empty()) {
    around = (drawn + cv::Point(-3, -3) + cv::Size(6, 6)) & cv::Rect(0, 0, out.mask.cols, out.mask.rows);
    cv::Mat inner, outer;
    cv::erode(out.mask(around), inner, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
    cv::dilate(out.mask(around), outer, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
    band = outer - inner;
  }
  const auto in_band = [&](int u, int v) {
    return around.contains({u, v}) && band.at<uchar>(v - around.y, u - around.x);
  };

  // The contour generator of the polyhedral model: grid edges between a quad
  // facing the camera and one facing away, sampled about every pixel of their
  // projection (the outline of the mask is made of such edges).
  for (const ProjectedGrid& g : grids) {
    const int n1 = g.grid->azimuths(), n2 = g.grid->polars();
    const auto sample_edge = [&](std::size_t a_index, std::size_t b_index) {
      const Eigen::Vector3d& a = g.in_camera[a_index];
      const Eigen::Vector3d& b = g.in_camera[b_index];
      const int samples = std::max(1, int(std::ceil(cv::norm(g.projected[a_index] - g.projected[b_index]))));
      for (int s = 0; s < samples; ++s) {
        const Eigen::Vector3d point = a + (b - a) * ((s + 0.5) / samples);
        const cv::Point2d p = camera.project(point);
        const int u = int(rounded(p.x)), v = int(rounded(p.y));
        if (!in_band(u, v)) continue;
        out.points.push_back(r.transpose() * (point - t));
        out.image_points.push_back(p);
      }
    };
    for (int j = 0; j + 1 < n2; ++j)
      for (int i = 0; i < n1; ++i) {
        const signed char f = g.facing[std::size_t(j) * n1 + i];
        if (f == 0) continue;
        // Edge shared with the next quad in azimuth: vertices (i+1, j), (i+1, j+1).
        const signed char next_azimuth = g.facing[std::size_t(j) * n1 + (i + 1 == n1 ? 0 : i + 1)];
        if (next_azimuth != 0 && next_azimuth != f) sample_edge(g.at(i + 1, j), g.at(i + 1, j + 1));
        // Edge shared with the next quad in polar angle: vertices (i, j+1), (i+1, j+1).
        if (j + 2 < n2) {
          const signed char next_polar = g.facing[std::size_t(j + 1) * n1 + i];
          if (next_polar != 0 && next_polar != f) sample_edge(g.at(i, j + 1), g.at(i + 1, j + 1));
        }
      }
  }
  return out;
}

ModelSilhouette extract_silhouette(const SurfaceGrid& surface, const CameraModel& camera, const Pose& cMo) {
  return extract_silhouette(std::vector<SurfaceGrid>{surface}, camera, cMo);
}

}  // namespace visatec::silhouette
