#pragma once
// The 3D silhouette of a surface model seen by a camera (seed 4.4.3, after
// [62]): the model's grid quads are projected into a virtual image, and the
// model points on the contour generator (grid edges between a quad facing the
// camera and one facing away) that land on the outline of that image are the
// silhouette; contour generator points inside the outline are hidden by the
// model itself.
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/silhouette/surface_grid.hpp"

namespace visatec::silhouette {

struct ModelSilhouette {
  std::vector<Eigen::Vector3d> points;     // object frame
  std::vector<cv::Point2d> image_points;   // their pin-hole projections, pixels
  cv::Mat mask;                            // CV_8U camera.width x camera.height, 255 on the projected model
};

// Pin-hole projection (the camera's distortion is not applied: image points
// are undistorted before they are compared with it). Quads with a corner
// behind the camera are left out.
ModelSilhouette extract_silhouette(const SurfaceGrid& surface, const CameraModel& camera, const Pose& cMo);
// Several parts: one virtual image of all, the silhouette on its outline.
ModelSilhouette extract_silhouette(const std::vector<SurfaceGrid>& surfaces, const CameraModel& camera,
                                   const Pose& cMo);

}  // namespace visatec::silhouette
