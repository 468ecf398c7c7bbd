#include "visatec/calib/chessboard.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace visatec::calib {

std::vector<cv::Point3f> chessboard_points(const Chessboard& board) {
  if (board.cols < 2 || board.rows < 2 || !(board.square > 0))
    throw CalibrationError("chessboard: needs at least 2 x 2 inner corners and a positive square size");
  std::vector<cv::Point3f> points;
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c) points.emplace_back(float(c * board.square), float(r * board.square), 0.0f);
  return points;
}

std::optional<std::vector<cv::Point2f>> find_chessboard(const cv::Mat& image, const Chessboard& board) {
  if (image.empty()) throw CalibrationError("find_chessboard: empty image");
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  else
    gray = image;
  if (gray.depth() != CV_8U) gray.convertTo(gray, CV_8U);
  std::vector<cv::Point2f> corners;
  const cv::Size pattern(board.cols, board.rows);
  if (!cv::findChessboardCorners(gray, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return std::nullopt;
  // Half the distance to the nearest neighbouring corner bounds the search
  // window, so small boards in small images are not pulled to the next corner.
  double spacing = 1e9;
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c + 1 < board.cols; ++c)
      spacing = std::min(spacing, double(cv::norm(corners[r * board.cols + c] - corners[r * board.cols + c + 1])));
  const int half_window = std::clamp(int(std::floor(spacing * 0.4)), 2, 11);
  cv::cornerSubPix(gray, corners, cv::Size(half_window, half_window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  return corners;
}

std::optional<Pose> board_pose(const cv::Mat& image, const CameraModel& camera, const Chessboard& board) {
  const auto corners = find_chessboard(image, board);
  if (!corners) return std::nullopt;
  cv::Vec3d rvec, tvec;
  const cv::Mat K(camera.camera_matrix);
  if (!cv::solvePnP(chessboard_points(board), *corners, K, camera.distortion, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE))
    return std::nullopt;
  return Pose::from_array({tvec[0], tvec[1], tvec[2], rvec[0], rvec[1], rvec[2]});
}

}  // namespace visatec::calib
