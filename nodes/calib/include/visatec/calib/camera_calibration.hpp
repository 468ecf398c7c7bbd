#pragma once
// Intrinsic camera calibration from chessboard views (cv::calibrateCamera).
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/calib/chessboard.hpp"

namespace visatec::calib {

// Which distortion coefficients are estimated: none (all fixed at zero),
// radial (k1, k2), full (k1, k2, p1, p2, k3).
enum class DistortionModel { None, Radial, Full };
DistortionModel distortion_model(const std::string& name);  // "none" | "radial" | "full"

struct CameraCalibration {
  CameraModel camera;         // intrinsics and distortion; wMc unset
  double rms = 0.0;           // RMS reprojection error, pixels
  std::vector<bool> found;    // per input image: was the board detected
  std::vector<Pose> cMo;      // board in camera, per image where found
};

// Throws CalibrationError when images differ in size or fewer than 3 boards are found.
CameraCalibration calibrate_camera(const std::vector<cv::Mat>& images, const Chessboard& board,
                                   DistortionModel model = DistortionModel::Full);
// The same from already detected corners (one vector per view).
CameraCalibration calibrate_camera(const std::vector<std::vector<cv::Point2f>>& corners, cv::Size image_size,
                                   const Chessboard& board, DistortionModel model = DistortionModel::Full);

}  // namespace visatec::calib
