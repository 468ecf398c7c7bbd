#include "visatec/silhouette/silhouette_pose.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <tbb/parallel_for.h>
#include <opencv2/imgproc.hpp>

#include "visatec/silhouette/model_silhouette.hpp"
#include "visatec/silhouette/point_line_pose.hpp"

namespace visatec::silhouette {
namespace {

cv::Mat outline_channel(const cv::Mat& image, OutlineChannel which) {
  cv::Mat eight;
  if (image.depth() == CV_8U)
    eight = image;
  else if (image.depth() == CV_16U)
    image.convertTo(eight, CV_8U, 1.0 / 257.0);
  else
    image.convertTo(eight, CV_8U, 255.0);
  if (eight.channels() == 1) return eight;
  std::vector<cv::Mat> channels;
  cv::split(eight, channels);
  cv::Mat brightest = channels[0].clone(), darkest = channels[0].clone();  // cv::max assigns in place
  for (std::size_t c = 1; c < std::min<std::size_t>(channels.size(), 3); ++c) {
    brightest = cv::max(brightest, channels[c]);
    darkest = cv::min(darkest, channels[c]);
  }
  if (which == OutlineChannel::brightness) return brightest;
  cv::Mat chroma = brightest - darkest;
  return chroma;
}

// Mask pixels within `radius` of the mask's edge.
cv::Mat outline_band(const cv::Mat& mask, int radius) {
  cv::Mat inner;
  cv::erode(mask, inner, cv::getStructuringElement(cv::MORPH_RECT, {2 * radius + 1, 2 * radius + 1}));
  return mask - inner;
}

// Points in square buckets: the nearest one to a query searches rings of
// buckets outwards until no closer point can be left.
class NearestPoints {
 public:
  NearestPoints(const std::vector<cv::Point2d>& points, int width, int height)
      : points_(points), columns_(std::max(1, width / kCell + 2)), rows_(std::max(1, height / kCell + 2)),
        first_(std::size_t(columns_) * rows_ + 1, 0), members_(points.size()) {
    // The buckets in one array (a counting sort), each in the points' order.
    std::vector<std::size_t> bucket_of(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) ++first_[(bucket_of[k] = index(cell_of(points[k]))) + 1];
    for (std::size_t b = 1; b < first_.size(); ++b) first_[b] += first_[b - 1];
    std::vector<std::size_t> next(first_.begin(), first_.end() - 1);
    for (std::size_t k = 0; k < points.size(); ++k) members_[next[bucket_of[k]]++] = k;
  }
  // The distance to the nearest point (INFINITY when there are none), its index in `nearest`.
  double nearest(const cv::Point2d& query, std::size_t& nearest) const {
    const cv::Point c = cell_of(query);
    double best = INFINITY;
    for (int ring = 0; ring < std::max(columns_, rows_); ++ring) {
      if (best < double(ring - 1) * kCell) break;  // every point further out is at least this far
      for (int y = c.y - ring; y <= c.y + ring; ++y)
        for (int x = c.x - ring; x <= c.x + ring; ++x) {
          if (std::max(std::abs(x - c.x), std::abs(y - c.y)) != ring || x < 0 || y < 0 || x >= columns_ || y >= rows_)
            continue;
          const std::size_t b = index({x, y});
          for (std::size_t m = first_[b]; m < first_[b + 1]; ++m) {
            const std::size_t k = members_[m];
            const cv::Point2d d = points_[k] - query;
            const double d2 = d.dot(d);
            if (d2 < best * best) {
              best = std::sqrt(d2);
              nearest = k;
            }
          }
        }
    }
    return best;
  }

 private:
  static constexpr int kCell = 8;  // pixels
  cv::Point cell_of(const cv::Point2d& p) const {
    return {std::clamp(int(std::floor(p.x / kCell)) + 1, 0, columns_ - 1),
            std::clamp(int(std::floor(p.y / kCell)) + 1, 0, rows_ - 1)};
  }
  std::size_t index(const cv::Point& c) const { return std::size_t(c.y) * columns_ + c.x; }
  const std::vector<cv::Point2d>& points_;
  int columns_, rows_;
  std::vector<std::size_t> first_;    // bucket b holds members_[first_[b] .. first_[b + 1])
  std::vector<std::size_t> members_;  // point indices
};

double region_overlap(const cv::Mat& model, const cv::Mat& image, double margin) {
  const cv::Rect box = cv::boundingRect(model);
  if (box.area() == 0) return 0.0;
  const int m = int(std::ceil(margin));
  const cv::Rect roi = (box + cv::Point(-m, -m) + cv::Size(2 * m, 2 * m)) & cv::Rect(0, 0, model.cols, model.rows);
  const cv::Mat a = model(roi), b = image(roi);
  const double both = cv::countNonZero(a & b), either = cv::countNonZero(a | b);
  return either > 0 ? both / either : 0.0;
}

// The start moved across the line of sight so that the model's region and the
// image's region near it have one centroid (twice: the window moves with it).
Pose centroid_aligned(const Surfaces& surfaces, const cv::Mat& image_mask, const CameraModel& camera, Pose cMo) {
  for (int round = 0; round < 2; ++round) {
    const cv::Mat model = extract_silhouette(surfaces, camera, cMo).mask;
    const cv::Rect box = cv::boundingRect(model);
    if (box.area() == 0 || cMo.translation.z() <= 0.0) break;
    const int m = std::max(box.width, box.height) / 2;
    const cv::Rect window =
        (box + cv::Point(-m, -m) + cv::Size(2 * m, 2 * m)) & cv::Rect(0, 0, image_mask.cols, image_mask.rows);
    const cv::Moments image_moments = cv::moments(image_mask(window), true);
    const cv::Moments model_moments = cv::moments(model(window), true);
    if (image_moments.m00 < 0.3 * model_moments.m00 || model_moments.m00 <= 0.0) break;
    const double du = image_moments.m10 / image_moments.m00 - model_moments.m10 / model_moments.m00;
    const double dv = image_moments.m01 / image_moments.m00 - model_moments.m01 / model_moments.m00;
    cMo.translation.x() += du / camera.fx() * cMo.translation.z();
    cMo.translation.y() += dv / camera.fy() * cMo.translation.z();
  }
  return cMo;
}

}  // namespace

ImageOutline image_outline(const cv::Mat& image, const CameraModel& camera, double threshold,
                           OutlineChannel channel) {
  if (image.empty()) throw std::invalid_argument("image_outline: empty image");
  const cv::Mat grey = outline_channel(image, channel);
  ImageOutline out;
  if (threshold <= 0.0)
    out.threshold = cv::threshold(grey, out.mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_TRIANGLE);
  else
    out.threshold = cv::threshold(grey, out.mask, threshold, 255, cv::THRESH_BINARY);
  // The sub-pixel edge is where the grey level crosses half-way between the
  // object just inside and the background just outside (an antialiased edge
  // pixel's coverage), found locally: shading makes the object's faces differ.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(out.mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const cv::Point steps[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const auto& contour : contours) {
    if (contour.size() < 12) continue;  // specks
    const std::size_t n = contour.size();
    for (std::size_t k = 0; k < n; ++k) {
      const cv::Point& p = contour[k];
      const double inside = grey.at<uchar>(p);
      cv::Point2d shift(0, 0);
      int outside_neighbours = 0;
      for (const cv::Point& s : steps) {
        const cv::Point q = p + s;
        if (q.x < 0 || q.y < 0 || q.x >= grey.cols || q.y >= grey.rows || out.mask.at<uchar>(q)) continue;
        const double outside = grey.at<uchar>(q);
        const cv::Point deeper = p - 2 * s;
        double object = inside;
        if (deeper.x >= 0 && deeper.y >= 0 && deeper.x < grey.cols && deeper.y < grey.rows && out.mask.at<uchar>(deeper))
          object = std::max(object, double(grey.at<uchar>(deeper)));
        const double crossing = 0.5 * (object + outside);
        const double t = inside > outside ? std::clamp((inside - crossing) / (inside - outside), 0.0, 1.0) : 0.5;
        shift += t * cv::Point2d(s);
        ++outside_neighbours;
      }
      if (outside_neighbours == 0) continue;  // on the image border
      out.points.push_back(cv::Point2d(p) + shift / outside_neighbours);
      const cv::Point2d along = cv::Point2d(contour[(k + 3) % n] - contour[(k + n - 3) % n]);
      const double length = cv::norm(along);
      out.tangents.push_back(length > 0.0 ? along / length : cv::Point2d(1, 0));
    }
  }
  if (!camera.distortion.empty() && !out.points.empty()) {
    std::vector<cv::Point2d> ideal;
    std::vector<cv::Point2d> ahead(out.points.size()), ideal_ahead;
    for (std::size_t k = 0; k < ahead.size(); ++k) ahead[k] = out.points[k] + out.tangents[k];
    cv::undistortPoints(out.points, ideal, cv::Mat(camera.camera_matrix), camera.distortion, cv::noArray(),
                        cv::Mat(camera.camera_matrix));
    cv::undistortPoints(ahead, ideal_ahead, cv::Mat(camera.camera_matrix), camera.distortion, cv::noArray(),
                        cv::Mat(camera.camera_matrix));
    for (std::size_t k = 0; k < ideal.size(); ++k) {
      const cv::Point2d along = ideal_ahead[k] - ideal[k];
      const double length = cv::norm(along);
      out.tangents[k] = length > 0.0 ? along / length : cv::Point2d(1, 0);
    }
    out.points = std::move(ideal);
  }
  return out;
}

namespace {

std::vector<Surfaces> approximation_levels(const SurfaceModel& model, const std::vector<int>& phase_vectors) {
  if (phase_vectors.empty()) throw std::invalid_argument("estimate_pose: no low-pass levels");
  std::vector<Surfaces> levels;
  for (int level : phase_vectors) {
    Surfaces parts;
    for (const SurfaceGrid& grid : model.at(level)) {
      const auto [azimuth_step, polar_step] = subsampling_steps(grid, 4 * level);
      parts.push_back(subsampled(grid, azimuth_step, polar_step));
    }
    levels.push_back(std::move(parts));
  }
  return levels;
}

// One view's projection rays: the outline points near the start's silhouette,
// thinned evenly, with the planes across the outline; and where the view's
// camera is in the frame the pose is solved in (r): rMc.
struct ViewRays {
  const CameraModel* camera = nullptr;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();   // rMc
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();         // the camera centre in r
  bool is_reference = true;                                 // r is this camera's frame
  Pose cMr;                                                 // r in this camera
  std::vector<cv::Point2d> image;
  std::vector<Eigen::Vector3d> rays, across;
};

ViewRays view_rays(const ImageOutline& outline, const CameraModel& camera, const Surfaces& coarse, const Pose& cMo,
                   const SilhouettePoseOptions& options) {
  ViewRays view;
  view.camera = &camera;
  const ModelSilhouette start = extract_silhouette(coarse, camera, cMo);
  if (cv::countNonZero(start.mask) == 0) return view;
  cv::Mat not_edge = 255 - outline_band(start.mask, 1), distance;
  cv::distanceTransform(not_edge, distance, cv::DIST_L2, 3);
  std::vector<cv::Point2d> near, near_tangents;
  for (std::size_t k = 0; k < outline.points.size(); ++k) {
    const cv::Point2d& p = outline.points[k];
    const int u = std::clamp(int(std::lround(p.x)), 0, camera.width - 1);
    const int v = std::clamp(int(std::lround(p.y)), 0, camera.height - 1);
    if (distance.at<float>(v, u) <= options.search_radius) {
      near.push_back(p);
      near_tangents.push_back(outline.tangents[k]);
    }
  }
  const std::size_t stride = std::max<std::size_t>(1, (near.size() + options.max_rays - 1) / options.max_rays);
  const cv::Matx33d k_inverse = camera.camera_matrix.inv();
  for (std::size_t i = 0; i < near.size(); i += stride) {
    const cv::Vec3d d = k_inverse * cv::Vec3d(near[i].x, near[i].y, 1.0);
    view.image.push_back(near[i]);
    view.rays.emplace_back(d[0] / d[2], d[1] / d[2], 1.0);
    // The plane through the camera centre and the outline's tangent line.
    const cv::Vec3d t = k_inverse * cv::Vec3d(near_tangents[i].x, near_tangents[i].y, 0.0);
    view.across.push_back(view.rays.back().cross(Eigen::Vector3d(t[0], t[1], t[2])).normalized());
  }
  return view;
}

// One view's ray-point pairs at the pose rMo, in r; false when its silhouette
// has too few points.
bool view_pairs(const ViewRays& view, const Surfaces& grid, const Pose& rMo, const SilhouettePoseOptions& options,
                std::vector<RayPointPair>& pairs, double& squares) {
  const ModelSilhouette silhouette = extract_silhouette(grid, *view.camera, view.is_reference ? rMo : view.cMr * rMo);
  if (silhouette.points.size() < 6) return false;
  // Nearest silhouette point per ray, compared in the image.
  const NearestPoints lookup(silhouette.image_points, view.camera->width, view.camera->height);
  std::vector<double> distances(view.rays.size());
  std::vector<std::size_t> nearest(view.rays.size());
  for (std::size_t r = 0; r < view.rays.size(); ++r) distances[r] = lookup.nearest(view.image[r], nearest[r]);
  std::vector<double> sorted = distances;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double gate = std::max(2.0, 3.0 * sorted[sorted.size() / 2]);
  for (std::size_t r = 0; r < view.rays.size(); ++r)
    if (distances[r] <= gate) {
      RayPointPair pair = ray_through(view.rays[r], silhouette.points[nearest[r]]);
      if (options.across_outline) pair.across = view.across[r];
      if (!view.is_reference) {
        // The ray through this camera's centre, seen from r.
        pair.direction = view.rotation * pair.direction;
        pair.moment = view.centre.cross(pair.direction);
        pair.across = view.rotation * pair.across;
      }
      pairs.push_back(pair);
      squares += distances[r] * distances[r];
    }
  return true;
}

struct FitOverViews {
  Pose rMo;
  bool converged_somewhere = false;  // false: some round had no usable view, rMo is the start
  int iterations = 0;
  double rms_pixels = 0.0;
};

// Steps 2-6 of the algorithm over every view at once: each round extracts
// every view's silhouette, pairs its rays with it, and solves one point-line
// problem in r for all.
FitOverViews fit_over_views(const std::vector<ViewRays>& views, const std::vector<Surfaces>& levels, const Pose& rMo_start,
                            const SilhouettePoseOptions& options) {
  FitOverViews fit{rMo_start, false, 0, 0.0};
  Pose rMo = rMo_start;
  for (const Surfaces& grid : levels) {
    for (int it = 0; it < options.iterations; ++it) {
      // The views' silhouettes in parallel (each a rasterisation of the
      // model), joined in view order, so the result does not depend on the
      // threads.
      std::vector<std::vector<RayPointPair>> view_pairs_of(views.size());
      std::vector<double> view_squares(views.size(), 0.0);
      std::vector<char> usable(views.size(), 0);
      tbb::parallel_for(std::size_t(0), views.size(), [&](std::size_t v) {
        if (views[v].rays.size() >= 6)
          usable[v] = view_pairs(views[v], grid, rMo, options, view_pairs_of[v], view_squares[v]);
      });
      std::vector<RayPointPair> pairs;
      double squares = 0.0;
      bool any = false;
      for (std::size_t v = 0; v < views.size(); ++v) {
        if (!usable[v]) continue;
        any = true;
        pairs.insert(pairs.end(), view_pairs_of[v].begin(), view_pairs_of[v].end());
        squares += view_squares[v];
      }
      ++fit.iterations;
      if (!any) return fit;  // the start
      fit.rms_pixels = pairs.empty() ? 0.0 : std::sqrt(squares / pairs.size());
      const Pose next = solve_point_line_pose(pairs, rMo, options.solver_iterations, 0.0).cMo;
      const double motion = rotation_distance(next, rMo) + translation_distance(next, rMo);
      rMo = next;
      if (motion < (&grid == &levels.back() ? options.tolerance : options.coarse_tolerance)) break;
    }
  }
  fit.rMo = rMo;
  fit.converged_somewhere = true;
  return fit;
}

}  // namespace

SilhouettePoseResult estimate_pose(const ImageOutline& outline, const CameraModel& camera, const SurfaceModel& model,
                                   const Pose& cMo_start, const SilhouettePoseOptions& options) {
  SilhouettePoseResult result;
  result.cMo = cMo_start;
  const std::vector<Surfaces> levels = approximation_levels(model, options.levels);
  Pose cMo = cMo_start;
  if (options.align_centroid) cMo = centroid_aligned(levels.front(), outline.mask, camera, cMo);
  const ViewRays view = view_rays(outline, camera, levels.front(), cMo, options);
  result.rays = view.rays.size();
  if (view.rays.size() < 6) return result;
  const FitOverViews fit = fit_over_views({view}, levels, cMo, options);
  result.iterations = fit.iterations;
  result.rms_pixels = fit.rms_pixels;
  if (!fit.converged_somewhere) return result;
  result.cMo = fit.rMo;
  result.fit = region_overlap(extract_silhouette(levels.back(), camera, fit.rMo).mask, outline.mask, options.search_radius);
  return result;
}

std::vector<SilhouettePoseResult> estimate_poses(const ImageOutline& outline, const CameraModel& camera,
                                                 const SurfaceModel& model, const std::vector<Pose>& cMo_starts,
                                                 const SilhouettePoseOptions& options) {
  std::vector<SilhouettePoseResult> results(cMo_starts.size());
  tbb::parallel_for(std::size_t(0), cMo_starts.size(), [&](std::size_t k) {
    results[k] = estimate_pose(outline, camera, model, cMo_starts[k], options);
  });
  return results;
}

MultiViewPoseResult estimate_pose(const std::vector<OutlineView>& views, const SurfaceModel& model, const Pose& wMo_start,
                                  const SilhouettePoseOptions& options) {
  if (views.empty()) throw std::invalid_argument("estimate_pose: no views");
  for (const OutlineView& v : views)
    if (!v.camera.wMc) throw std::invalid_argument("estimate_pose over views: every view's camera needs its wMc");
  MultiViewPoseResult result;
  result.wMo = wMo_start;
  const std::vector<Surfaces> levels = approximation_levels(model, options.levels);
  // Solved in the newest view's camera (r), which keeps the twist's
  // linearisation about a point near the object, as for one view.
  const OutlineView& newest = views.back();
  const Pose& wMr = *newest.camera.wMc;
  const Pose rMw = wMr.inverse();
  Pose rMo = rMw * wMo_start;
  if (options.align_centroid) rMo = centroid_aligned(levels.front(), newest.outline.mask, newest.camera, rMo);
  // Each view's rays in parallel (a silhouette and a distance transform each).
  std::vector<ViewRays> rays(views.size());
  tbb::parallel_for(std::size_t(0), views.size(), [&](std::size_t k) {
    const OutlineView& v = views[k];
    const bool is_newest = &v == &newest;
    const Pose rMc = is_newest ? Pose{} : rMw * *v.camera.wMc;
    const Pose cMr = rMc.inverse();
    ViewRays view = view_rays(v.outline, v.camera, levels.front(), is_newest ? rMo : cMr * rMo, options);
    view.is_reference = is_newest;
    view.rotation = rMc.rotation_matrix();
    view.centre = rMc.translation;
    view.cMr = cMr;
    rays[k] = std::move(view);
  });
  for (const ViewRays& view : rays) result.rays += view.rays.size();
  const FitOverViews fit = fit_over_views(rays, levels, rMo, options);
  result.iterations = fit.iterations;
  result.rms_pixels = fit.rms_pixels;
  if (!fit.converged_somewhere) return result;
  result.wMo = wMr * fit.rMo;
  result.fit = region_overlap(extract_silhouette(levels.back(), newest.camera, fit.rMo).mask, newest.outline.mask,
                              options.search_radius);
  return result;
}

std::vector<std::size_t> distinct_poses(const std::vector<Pose>& poses, double rotation, double translation) {
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    bool repeats = false;
    for (std::size_t earlier : kept)
      repeats = repeats || (rotation_distance(poses[k], poses[earlier]) <= rotation &&
                            translation_distance(poses[k], poses[earlier]) <= translation);
    if (!repeats) kept.push_back(k);
  }
  return kept;
}

std::vector<MultiViewPoseResult> estimate_poses(const std::vector<OutlineView>& views, const SurfaceModel& model,
                                                const std::vector<Pose>& wMo_starts,
                                                const SilhouettePoseOptions& options) {
  std::vector<MultiViewPoseResult> results(wMo_starts.size());
  tbb::parallel_for(std::size_t(0), wMo_starts.size(), [&](std::size_t k) {
    results[k] = estimate_pose(views, model, wMo_starts[k], options);
  });
  return results;
}

std::vector<MultiViewPoseResult> refit_over_views(const std::vector<OutlineView>& views, const SurfaceModel& model,
                                                  const std::vector<SilhouettePoseResult>& single, double min_fit,
                                                  const SilhouettePoseOptions& options) {
  if (views.empty() || !views.back().camera.wMc)
    throw std::invalid_argument("refit_over_views: needs views, the newest with its camera's wMc");
  std::vector<Pose> poses;
  for (const SilhouettePoseResult& s : single)
    if (poses.empty() || s.fit >= min_fit) poses.push_back(s.cMo);
  const Pose& wMc = *views.back().camera.wMc;
  std::vector<Pose> starts;
  for (std::size_t k : distinct_poses(poses, kSamePoseRotation, kSamePoseTranslation)) starts.push_back(wMc * poses[k]);
  return estimate_poses(views, model, starts, options);
}

SilhouettePoseResult estimate_pose(const cv::Mat& image, const CameraModel& camera, const SurfaceModel& model,
                                   const Pose& cMo_start, const SilhouettePoseOptions& options) {
  return estimate_pose(image_outline(image, camera, options.threshold, options.channel), camera, model, cMo_start,
                       options);
}

}  // namespace visatec::silhouette
