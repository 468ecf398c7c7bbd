#pragma once
// Chessboard calibration targets: the board's corner grid in its own frame and
// sub-pixel corner detection in images.
#include <optional>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"

namespace visatec::calib {

class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Chessboard {
  int cols = 9;          // inner corners along a row (OpenCV pattern width)
  int rows = 6;          // inner corners along a column
  double square = 0.025; // square side, metres
};

// Inner corner (r, c) at (c * square, r * square, 0), in OpenCV's row-major
// detection order. Throws CalibrationError for a board under 2 x 2.
std::vector<cv::Point3f> chessboard_points(const Chessboard& board);

// The board's inner corners refined to sub-pixel accuracy (cornerSubPix with
// a window sized to the imaged squares), or nullopt when it is not found.
std::optional<std::vector<cv::Point2f>> find_chessboard(const cv::Mat& image, const Chessboard& board);

// The board in the camera, cMo, by solvePnP on the detected corners (with the
// camera's distortion); nullopt when the board is not found.
std::optional<Pose> board_pose(const cv::Mat& image, const CameraModel& camera, const Chessboard& board);

}  // namespace visatec::calib
