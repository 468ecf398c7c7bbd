#include "visatec/silhouette/model_silhouette.hpp"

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

  std::size_t at(int i, int j) const {
    const int n1 = grid->azimuths();
    return std::size_t(j) * n1 + std::size_t((i + n1) % n1);
  }
};

// Projects the grid and fills its front-facing quads into `mask`.
ProjectedGrid project_and_fill(const SurfaceGrid& surface, const CameraModel& camera, const Eigen::Matrix3d& r,
                               const Eigen::Vector3d& t, cv::Mat& mask) {
  const int n1 = surface.azimuths(), n2 = surface.polars();
  ProjectedGrid g{&surface, std::vector<Eigen::Vector3d>(std::size_t(n1) * n2),
                  std::vector<cv::Point2d>(std::size_t(n1) * n2), std::vector<signed char>(std::size_t(n1) * (n2 - 1), 0)};
  std::vector<char> in_front(g.in_camera.size());
  for (int j = 0; j < n2; ++j)
    for (int i = 0; i < n1; ++i) {
      const std::size_t k = g.at(i, j);
      g.in_camera[k] = r * surface.point(i, j) + t;
      in_front[k] = g.in_camera[k].z() > 1e-6;
      if (in_front[k]) g.projected[k] = camera.project(g.in_camera[k]);
    }
  constexpr int kShift = 4;  // sub-pixel vertices for fillConvexPoly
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
      g.facing[std::size_t(j) * n1 + i] = front ? 1 : -1;
      if (!front) continue;
      cv::Point corners[4];
      for (int k = 0; k < 4; ++k)
        corners[k] = cv::Point(int(std::lround(g.projected[c[k]].x * (1 << kShift))),
                               int(std::lround(g.projected[c[k]].y * (1 << kShift))));
      cv::fillConvexPoly(mask, corners, 4, cv::Scalar(255), cv::LINE_8, kShift);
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
  for (const SurfaceGrid& surface : surfaces) grids.push_back(project_and_fill(surface, camera, r, t, out.mask));

  // The outline band of all parts together: within 2 pixels inside and 1
  // outside the mask's edge.
  cv::Mat inner, outer;
  cv::erode(out.mask, inner, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
  cv::dilate(out.mask, outer, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  const cv::Mat band = outer - inner;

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
        const int u = int(std::lround(p.x)), v = int(std::lround(p.y));
        if (u < 0 || v < 0 || u >= camera.width || v >= camera.height || !band.at<uchar>(v, u)) continue;
        out.points.push_back(r.transpose() * (point - t));
        out.image_points.push_back(p);
      }
    };
    for (int j = 0; j + 1 < n2; ++j)
      for (int i = 0; i < n1; ++i) {
        const signed char f = g.facing[std::size_t(j) * n1 + i];
        if (f == 0) continue;
        // Edge shared with the next quad in azimuth: vertices (i+1, j), (i+1, j+1).
        const signed char next_azimuth = g.facing[std::size_t(j) * n1 + (i + 1) % n1];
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
