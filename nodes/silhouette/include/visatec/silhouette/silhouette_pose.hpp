#pragma once
// Pose from the silhouette (seed 4.4.3), the iterative algorithm:
//   1. projection rays of the image contour's points (camera model),
//   2. the current low-pass model projected into a virtual image,
//   3. its 3D silhouette extracted (model_silhouette.hpp),
//   4. each ray matched to its nearest silhouette point and the rigid motion
//      minimising the point-line distances solved (point_line_pose.hpp),
//   5. the model moved, and again from 2 until the motion is negligible,
//   6. then the same at the next, finer low-pass level.
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/silhouette/surface_model.hpp"

namespace visatec::silhouette {

// What separates object and background: the brightest channel (lit objects on
// a dark background), or the chroma, brightest minus darkest channel (a
// coloured object on a grey background, its shadowed faces included, which
// are as dark as the shadows beside them).
enum class OutlineChannel { brightness, chroma };

// The object's outline in the image: a grey-level threshold on the outline
// channel, the outer contours of
// the thresholded regions, each contour pixel moved to where the grey level
// crosses half-way between the object (two pixels further in) and its outside
// neighbours (sub-pixel), then undistorted
// to the pin-hole image of `camera`.
struct ImageOutline {
  std::vector<cv::Point2d> points;  // pin-hole pixel coordinates
  std::vector<cv::Point2d> tangents;  // unit, along the outline at each point
  cv::Mat mask;                     // CV_8U, 255 where the threshold is passed
  double threshold = 0.0;           // the grey level used
};
// threshold 0: the triangle threshold of the image's histogram (OpenCV's
// THRESH_TRIANGLE), which sits at the foot of the dark background's peak and
// so keeps the objects' shadowed faces.
ImageOutline image_outline(const cv::Mat& image, const CameraModel& camera, double threshold = 0.0,
                           OutlineChannel channel = OutlineChannel::brightness);

struct SilhouettePoseOptions {
  std::vector<int> levels = {5, 10, 20, kAllPhaseVectors};  // phase vectors, coarse to fine
  int iterations = 10;          // silhouette extractions per level at most
  int solver_iterations = 3;    // Gauss-Newton steps per set of correspondences
  double tolerance = 1e-6;          // the last level ends when the motion (radians + metres) is below this
  double coarse_tolerance = 1e-4;   // the levels before it: they only bring the pose near
  double search_radius = 40.0;  // pixels: image outline points further from the start's silhouette are not used
  int max_rays = 1000;          // the outline is thinned evenly to at most this many rays
  double threshold = 0.0;       // image_outline's; 0: the triangle threshold
  OutlineChannel channel = OutlineChannel::brightness;
  // Count only the point-line distances' component across the image outline
  // (RayPointPair::across); false: the whole distance, as the seed.
  bool across_outline = true;
  // Before anything else, move the start across the line of sight so that the
  // model's region and the image's region around it share their centroid: for
  // starts several centimetres off, whose outlines are too far apart for
  // nearest points to match. Off by default: clutter beside the object pulls
  // the centroid.
  bool align_centroid = false;
};

struct SilhouettePoseResult {
  Pose cMo;
  double fit = 0.0;          // intersection over union of the model's and the image's regions near the object
  double rms_pixels = 0.0;   // last matched rays' image distance to their silhouette points
  int iterations = 0;        // silhouette extractions
  std::size_t rays = 0;      // outline points used
};

// From an outline already extracted.
SilhouettePoseResult estimate_pose(const ImageOutline& outline, const CameraModel& camera, const SurfaceModel& model,
                                   const Pose& cMo_start, const SilhouettePoseOptions& options = {});
// Several starts on one outline, each fitted as estimate_pose does, in
// parallel (oneTBB); the results in the starts' order, the same as one call
// each.
std::vector<SilhouettePoseResult> estimate_poses(const ImageOutline& outline, const CameraModel& camera,
                                                 const SurfaceModel& model, const std::vector<Pose>& cMo_starts,
                                                 const SilhouettePoseOptions& options = {});
// From the image.
SilhouettePoseResult estimate_pose(const cv::Mat& image, const CameraModel& camera, const SurfaceModel& model,
                                   const Pose& cMo_start, const SilhouettePoseOptions& options = {});

// One view of a resting object for the fit over views: its outline and its
// camera, whose wMc says where it was taken (the robot's pose times the
// hand-eye transform).
struct OutlineView {
  ImageOutline outline;
  CameraModel camera;  // wMc required
};

struct MultiViewPoseResult {
  Pose wMo;
  double fit = 0.0;          // the newest view's region overlap, as SilhouettePoseResult::fit
  double rms_pixels = 0.0;   // over the matched rays of all views
  int iterations = 0;        // rounds of silhouette extraction, each over all views
  std::size_t rays = 0;      // outline points used, all views
};

// Pose over views on the silhouettes themselves: one object pose in the world
// fitted to the outlines of several views at once, every view's projection
// rays moved into the newest view's camera by their wMc, so that each
// round solves one point-line problem for all. One view constrains the tilt
// against its line of sight weakly (looking straight down on the flat socket a
// degree of tilt hardly changes its outline); views tens of degrees apart
// constrain each other's weak directions. The object must not move between
// the views; wMc errors (robot, hand-eye) enter the fit as they are. With one
// view it is the single-view estimate in the world.
MultiViewPoseResult estimate_pose(const std::vector<OutlineView>& views, const SurfaceModel& model,
                                  const Pose& wMo_start, const SilhouettePoseOptions& options = {});
// Which of `poses` (best first) start fits of their own: each one unless it
// lies within `rotation` (radians) and `translation` (metres) of an earlier
// one kept, whose fit it would repeat (in one basin the fit over views ends
// at the same pose: starts 1-3.5 deg apart on a survey of the socket ended
// within 0.001 deg of each other). The indices, in order.
std::vector<std::size_t> distinct_poses(const std::vector<Pose>& poses, double rotation, double translation);
// silhouette.Pose's tolerances for distinct_poses before its fit over views.
constexpr double kSamePoseRotation = 2.0 * 3.14159265358979323846 / 180.0;  // radians
constexpr double kSamePoseTranslation = 0.005;                                // metres
// Several starts over the same views, each fitted as estimate_pose does, in
// parallel (oneTBB); the results in the starts' order, the same as one call
// each.
std::vector<MultiViewPoseResult> estimate_poses(const std::vector<OutlineView>& views, const SurfaceModel& model,
                                                const std::vector<Pose>& wMo_starts,
                                                const SilhouettePoseOptions& options = {});
// The fits over `views` that the newest view's single-view fits lead to
// (`single`: ranked best first by their fit, cMo in the newest view's camera):
// the best one's, and those of the others whose fit reaches `min_fit`, one for
// fits within kSamePoseRotation and kSamePoseTranslation of a better one
// (distinct_poses); in parallel, in that order. silhouette.Pose's refinement
// over views.
std::vector<MultiViewPoseResult> refit_over_views(const std::vector<OutlineView>& views, const SurfaceModel& model,
                                                  const std::vector<SilhouettePoseResult>& single, double min_fit,
                                                  const SilhouettePoseOptions& options = {});

}  // namespace visatec::silhouette
