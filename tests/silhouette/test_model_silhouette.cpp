// The 3D silhouette's extraction against the plain one it speeds up: every
// front-facing quad filled in grid order over the whole image, the outline
// band from the whole image's erosion and dilation. The fast one skips quads
// whose pixels are set already and works around the drawn pixels only; the
// results must be the same, bit for bit.
#include <catch2/catch.hpp>

#include <random>

#include <opencv2/imgproc.hpp>

#include "silhouette_test_views.hpp"
#include "visatec/silhouette/model_silhouette.hpp"
#include "visatec/silhouette/surface_model.hpp"

using namespace visatec;
using namespace visatec::silhouette;

namespace {

ModelSilhouette plain_silhouette(const std::vector<SurfaceGrid>& surfaces, const CameraModel& camera, const Pose& cMo) {
  const Eigen::Matrix3d r = cMo.rotation_matrix();
  const Eigen::Vector3d t = cMo.translation;
  ModelSilhouette out;
  out.mask = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  struct Grid {
    int n1, n2;
    std::vector<Eigen::Vector3d> in_camera;
    std::vector<cv::Point2d> projected;
    std::vector<signed char> facing;
  };
  std::vector<Grid> grids;
  for (const SurfaceGrid& surface : surfaces) {
    const int n1 = surface.azimuths(), n2 = surface.polars();
    Grid g{n1, n2, std::vector<Eigen::Vector3d>(std::size_t(n1) * n2), std::vector<cv::Point2d>(std::size_t(n1) * n2),
           std::vector<signed char>(std::size_t(n1) * (n2 - 1), 0)};
    const auto at = [&](int i, int j) { return std::size_t(j) * n1 + std::size_t((i + n1) % n1); };
    std::vector<char> in_front(g.in_camera.size());
    for (int j = 0; j < n2; ++j)
      for (int i = 0; i < n1; ++i) {
        g.in_camera[at(i, j)] = r * surface.point(i, j) + t;
        in_front[at(i, j)] = g.in_camera[at(i, j)].z() > 1e-6;
        if (in_front[at(i, j)]) g.projected[at(i, j)] = camera.project(g.in_camera[at(i, j)]);
      }
    for (int j = 0; j + 1 < n2; ++j)
      for (int i = 0; i < n1; ++i) {
        const std::size_t c[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
        if (!(in_front[c[0]] && in_front[c[1]] && in_front[c[2]] && in_front[c[3]])) continue;
        const Eigen::Vector3d normal =
            (g.in_camera[c[3]] - g.in_camera[c[1]]).cross(g.in_camera[c[2]] - g.in_camera[c[0]]);
        const Eigen::Vector3d centre =
            0.25 * (g.in_camera[c[0]] + g.in_camera[c[1]] + g.in_camera[c[2]] + g.in_camera[c[3]]);
        const bool front = normal.dot(centre) < 0.0;
        g.facing[std::size_t(j) * n1 + i] = front ? 1 : -1;
        if (!front) continue;
        cv::Point corners[4];
        for (int k = 0; k < 4; ++k)
          corners[k] = cv::Point(int(std::lround(g.projected[c[k]].x * 16)), int(std::lround(g.projected[c[k]].y * 16)));
        cv::fillConvexPoly(out.mask, corners, 4, cv::Scalar(255), cv::LINE_8, 4);
      }
    grids.push_back(std::move(g));
  }
  cv::Mat inner, outer;
  cv::erode(out.mask, inner, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
  cv::dilate(out.mask, outer, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  const cv::Mat band = outer - inner;
  for (const Grid& g : grids) {
    const auto at = [&](int i, int j) { return std::size_t(j) * g.n1 + std::size_t((i + g.n1) % g.n1); };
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
    for (int j = 0; j + 1 < g.n2; ++j)
      for (int i = 0; i < g.n1; ++i) {
        const signed char f = g.facing[std::size_t(j) * g.n1 + i];
        if (f == 0) continue;
        const signed char next_azimuth = g.facing[std::size_t(j) * g.n1 + (i + 1) % g.n1];
        if (next_azimuth != 0 && next_azimuth != f) sample_edge(at(i + 1, j), at(i + 1, j + 1));
        if (j + 2 < g.n2) {
          const signed char next_polar = g.facing[std::size_t(j + 1) * g.n1 + i];
          if (next_polar != 0 && next_polar != f) sample_edge(at(i, j + 1), at(i + 1, j + 1));
        }
      }
  }
  return out;
}

void check_same(const ModelSilhouette& fast, const ModelSilhouette& plain) {
  REQUIRE(fast.mask.size() == plain.mask.size());
  CHECK(cv::countNonZero(fast.mask != plain.mask) == 0);
  REQUIRE(fast.points.size() == plain.points.size());
  REQUIRE(fast.image_points.size() == plain.image_points.size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < fast.points.size(); ++k)
    if (fast.points[k] != plain.points[k] || fast.image_points[k] != plain.image_points[k]) ++differing;
  CHECK(differing == 0);
}

}  // namespace

TEST_CASE("the fast silhouette extraction is the plain one, bit for bit, over random views of every object") {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> theta(0, 80), phi(0, 360), turn(-0.3, 0.3), shift(-0.12, 0.12), distance(0.12, 0.8);
  for (const std::string& object : object_names()) {
    const SurfaceModel model = SurfaceModel::of_object(object, {5, 144});
    for (int k = 0; k < 12; ++k) {
      // Near and far, some views cut by the image border or reaching behind the camera.
      test::SilhouetteView view = test::silhouette_view(k % 3 == 0 ? 160 : 320, k % 3 == 0 ? 120 : 240, theta(random),
                                                        phi(random), distance(random));
      const Pose cMo = test::perturbed(view.cMo, turn(random), Eigen::Vector3d(turn(random), turn(random), 1.0),
                                       Eigen::Vector3d::Zero(), Eigen::Vector3d(shift(random), shift(random), 0.0));
      INFO(object << " view " << k);
      for (std::size_t level = 0; level < model.levels().size(); ++level)
        check_same(extract_silhouette(model.level(level), view.camera, cMo),
                   plain_silhouette(model.level(level), view.camera, cMo));
    }
  }
  // Nothing in front of the camera: an empty mask, no points.
  const SurfaceModel model = SurfaceModel::of_object("power_socket", {144});
  const test::SilhouetteView view = test::silhouette_view(160, 120, 20, 0, 0.4);
  const Pose behind = Pose::from_array({0, 0, -0.5, 0, 0, 0});
  check_same(extract_silhouette(model.level(0), view.camera, behind), plain_silhouette(model.level(0), view.camera, behind));
  CHECK(cv::countNonZero(extract_silhouette(model.level(0), view.camera, behind).mask) == 0);
}
