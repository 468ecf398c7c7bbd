#include "visatec/calib/camera_calibration.hpp"

#include <opencv2/calib3d.hpp>

namespace visatec::calib {

DistortionModel distortion_model(const std::string& name) {
  if (name == "none") return DistortionModel::None;
  if (name == "radial") return DistortionModel::Radial;
  if (name == "full") return DistortionModel::Full;
  throw CalibrationError("distortion model '" + name + "' is not none, radial or full");
}

CameraCalibration calibrate_camera(const std::vector<std::vector<cv::Point2f>>& corners, cv::Size image_size,
                                   const Chessboard& board, DistortionModel model) {
  if (corners.size() < 3)
    throw CalibrationError("calibrate_camera: the board was found in " + std::to_string(corners.size()) +
                           " images, at least 3 are needed");
  const auto points = chessboard_points(board);
  for (const auto& view : corners)
    if (view.size() != points.size()) throw CalibrationError("calibrate_camera: a view has the wrong corner count");
  std::vector<std::vector<cv::Point3f>> object_points(corners.size(), points);
  int flags = 0;
  if (model == DistortionModel::Radial) flags = cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K3;
  if (model == DistortionModel::None)
    flags = cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3;
  cv::Mat K, D;
  std::vector<cv::Mat> rvecs, tvecs;
  CameraCalibration result;
  result.rms = cv::calibrateCamera(object_points, corners, image_size, K, D, rvecs, tvecs, flags,
                                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  result.camera.width = image_size.width;
  result.camera.height = image_size.height;
  result.camera.camera_matrix = cv::Matx33d(K);
  D = D.reshape(1, 1);
  result.camera.distortion.assign(D.begin<double>(), D.end<double>());
  for (std::size_t i = 0; i < rvecs.size(); ++i) {
    const cv::Vec3d r(rvecs[i]), t(tvecs[i]);
    result.cMo.push_back(Pose::from_array({t[0], t[1], t[2], r[0], r[1], r[2]}));
  }
  return result;
}

CameraCalibration calibrate_camera(const std::vector<cv::Mat>& images, const Chessboard& board, DistortionModel model) {
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<bool> found;
  cv::Size size;
  for (const auto& image : images) {
    if (image.empty()) throw CalibrationError("calibrate_camera: an image is empty");
    if (size.area() == 0) size = image.size();
    if (image.size() != size)
      throw CalibrationError("calibrate_camera: images differ in size (" + std::to_string(size.width) + "x" +
                             std::to_string(size.height) + " and " + std::to_string(image.cols) + "x" +
                             std::to_string(image.rows) + ")");
    auto view = find_chessboard(image, board);
    found.push_back(view.has_value());
    if (view) corners.push_back(std::move(*view));
  }
  auto result = calibrate_camera(corners, size, board, model);
  result.found = std::move(found);
  return result;
}

}  // namespace visatec::calib
