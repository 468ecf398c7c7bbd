#pragma once
// The virtual camera (seed 5.4, 6.3.2): renders a POV-Ray scene from a camera
// pose wMc with pin-hole intrinsics, so that a world point lands where the
// pin-hole model puts it. The scene file is plain SDL without camera or
// lights; the sim writes an include with the camera, lights A/B and the
// `VisatecWorld` transform, and includes the scene after it.
//
//   CameraModel camera = CameraModel::from_fov(640, 480, 60 * M_PI / 180);
//   cv::Mat image = visatec::sim::render("sim/scenes/milk_carton.pov", camera, wMc);
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/sim/render_options.hpp"

namespace visatec::sim {

// One view; an 8-bit BGR image of camera.width x camera.height. With
// distortion in `camera`, the view is rendered with ideal_camera_for(camera)
// and warped by apply_distortion. Throws SimError.
cv::Mat render(const std::filesystem::path& scene, const CameraModel& camera, const Pose& wMc,
               const RenderOptions& options = {});

// Several views in ONE povray process: the include holds a pose table and the
// animation frame number (+KFI1 +KFF<n>) picks the row, which saves the
// process start and scene set-up per view. Returns one image per pose, in order.
std::vector<cv::Mat> render_batch(const std::filesystem::path& scene, const CameraModel& camera,
                                  const std::vector<Pose>& wMc, const RenderOptions& options = {});

// The generated include: VisatecWorld, declarations, lights, the pose table and
// the camera. Exposed so tests and users can read what the renderer gets.
std::string view_include(const CameraModel& camera, const std::vector<Pose>& wMc, const RenderOptions& options);

// The distortion-free camera a distorted view is rendered with: the same
// focal lengths and skew, the image grown and the principal point shifted so
// that every pixel of the distorted image has its undistorted ray inside it
// (growth capped at 3x the size). `camera` itself when it has no distortion.
CameraModel ideal_camera_for(const CameraModel& camera);

// Warps an ideal pin-hole image, rendered with `ideal_camera`, into the view
// of `camera` with its distortion (OpenCV model): each output pixel takes the
// ideal image at its undistorted position. The one-camera form assumes the
// ideal image has camera's own intrinsics and size (its rim may turn black).
cv::Mat apply_distortion(const cv::Mat& ideal, const CameraModel& ideal_camera, const CameraModel& camera);
cv::Mat apply_distortion(const cv::Mat& ideal, const CameraModel& camera);

}  // namespace visatec::sim
