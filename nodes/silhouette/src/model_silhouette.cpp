#include "visatec/silhouette/model_silhouette.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace visatec::silhouette {

ModelSilhouette extract_silhouette(const SurfaceGrid& surface, const CameraModel& camera, const Pose& cMo) {
  const int n1 = surface.azimuths(), n2 = surface.polars();
  const Eigen::Matrix3d r = cMo.rotation_matrix();
  const Eigen::Vector3d t = cMo.translation;
  std::vector<Eigen::Vector3d> in_camera(std::size_t(n1) * n2);
  std::vector<cv::Point2d> projected(in_camera.size());
  std::vector<char> in_front(in_camera.size());
  const auto at = [n1](int i, int j) { return std::size_t(j) * n1 + std::size_t((i + n1) % n1); };
  for (int j = 0; j < n2; ++j)
    for (int i = 0; i < n1; ++i) {
      const std::size_t k = at(i, j);
      in_camera[k] = r * surface.point(i, j) + t;
      in_front[k] = in_camera[k].z() > 1e-6;
      if (in_front[k]) projected[k] = camera.project(in_camera[k]);
    }

  // Quad (i, j) spans azimuths i, i+1 and polars j, j+1; +1 faces the camera,
  // -1 faces away, 0 has a corner behind the camera.
  ModelSilhouette out;
  out.mask = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  constexpr int kShift = 4;  // sub-pixel vertices for fillConvexPoly
  std::vector<signed char> facing(std::size_t(n1) * (n2 - 1), 0);
  for (int j = 0; j + 1 < n2; ++j)
    for (int i = 0; i < n1; ++i) {
      const std::size_t c[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
      if (!(in_front[c[0]] && in_front[c[1]] && in_front[c[2]] && in_front[c[3]])) continue;
      // Outward normal: d(phi2) x d(phi1), from the diagonals.
      const Eigen::Vector3d normal = (in_camera[c[3]] - in_camera[c[1]]).cross(in_camera[c[2]] - in_camera[c[0]]);
      const Eigen::Vector3d centre = 0.25 * (in_camera[c[0]] + in_camera[c[1]] + in_camera[c[2]] + in_camera[c[3]]);
      const bool front = normal.dot(centre) < 0.0;
      facing[std::size_t(j) * n1 + i] = front ? 1 : -1;
      if (!front) continue;
      cv::Point corners[4];
      for (int k = 0; k < 4; ++k)
        corners[k] = cv::Point(int(std::lround(projected[c[k]].x * (1 << kShift))),
                               int(std::lround(projected[c[k]].y * (1 << kShift))));
      cv::fillConvexPoly(out.mask, corners, 4, cv::Scalar(255), cv::LINE_8, kShift);
    }
  // The outline band: within 2 pixels inside and 1 outside the mask's edge.
  cv::Mat inner, outer;
  cv::erode(out.mask, inner, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
  cv::dilate(out.mask, outer, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  const cv::Mat band = outer - inner;

  // The contour generator of the polyhedral model: grid edges between a quad
  // facing the camera and one facing away, sampled about every pixel of their
  // projection (the outline of the mask is made of such edges).
  const auto sample_edge = [&](std::size_t a_index, std::size_t b_index) {
    const Eigen::Vector3d& a = in_camera[a_index];
    const Eigen::Vector3d& b = in_camera[b_index];
    const int samples = std::max(1, int(std::ceil(cv::norm(projected[a_index] - projected[b_index]))));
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
      const signed char f = facing[std::size_t(j) * n1 + i];
      if (f == 0) continue;
      // Edge shared with the next quad in azimuth: vertices (i+1, j), (i+1, j+1).
      const signed char next_azimuth = facing[std::size_t(j) * n1 + (i + 1) % n1];
      if (next_azimuth != 0 && next_azimuth != f) sample_edge(at(i + 1, j), at(i + 1, j + 1));
      // Edge shared with the next quad in polar angle: vertices (i, j+1), (i+1, j+1).
      if (j + 2 < n2) {
        const signed char next_polar = facing[std::size_t(j + 1) * n1 + i];
        if (next_polar != 0 && next_polar != f) sample_edge(at(i, j + 1), at(i + 1, j + 1));
      }
    }
  return out;
}

}  // namespace visatec::silhouette
