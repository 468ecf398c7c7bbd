#include "visatec/engine/formats/camera_model.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <cstdint>
#include <stdexcept>

namespace visatec {

CameraModel CameraModel::from_fov(int width, int height, double horizontal_fov) {
  CameraModel m;
  m.width = width;
  m.height = height;
  const double f = (width / 2.0) / std::tan(horizontal_fov / 2.0);
  m.camera_matrix = cv::Matx33d(f, 0, (width - 1) / 2.0, 0, f, (height - 1) / 2.0, 0, 0, 1);
  return m;
}

cv::Point2d CameraModel::project(const Eigen::Vector3d& p) const {
  return {fx() * p.x() / p.z() + cx(), fy() * p.y() / p.z() + cy()};
}

CameraModel CameraModel::read(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw std::runtime_error(file.string() + ": camera file does not exist");
  // OpenCV 4.6's YAML parser loops for ever on some files holding a NUL byte;
  // a calibration file is text.
  {
    std::ifstream in(file, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find('\0') != std::string::npos)
      throw std::runtime_error(file.string() + ": not an OpenCV calibration file: it holds a NUL byte");
  }
  cv::FileStorage fs;
  // OpenCV's parser throws more than cv::Exception: a key starting with ':' in
  // a nested map is a std::length_error from inside FileStorage::open.
  try {
    fs.open(file.string(), cv::FileStorage::READ);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": not an OpenCV calibration file: " + e.what());
  }
  if (!fs.isOpened()) throw std::runtime_error(file.string() + ": cannot open camera file");
  CameraModel m;
  cv::Mat K, D;
  // A node of another shape than the reader expects (a list where a matrix
  // belongs, a matrix with fewer numbers than its size) is an OpenCV assertion;
  // the sizes are checked before OpenCV reads a matrix, since it allocates what
  // a corrupt header makes of them (51 GB for "cols: ,").
  bool square = true, few_coefficients = true;
  try {
    const cv::FileNode k = fs["camera_matrix"], d = fs["distortion_coefficients"];
    square = !k.isMap() || (int(k["rows"]) == 3 && int(k["cols"]) == 3);
    few_coefficients = !d.isMap() || (int(d["rows"]) >= 0 && int(d["cols"]) >= 0 &&
                                      std::int64_t(int(d["rows"])) * int(d["cols"]) <= 14);
    if (square && few_coefficients) {
      k >> K;
      d >> D;
    }
    fs["image_width"] >> m.width;
    fs["image_height"] >> m.height;
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": not an OpenCV calibration file: " + e.what());
  }
  if (!few_coefficients)
    throw std::runtime_error(file.string() + ": distortion_coefficients must be at most 14 numbers");
  if (K.rows != 3 || K.cols != 3 || K.channels() != 1)
    throw std::runtime_error(file.string() + ": camera_matrix must be 3x3");
  if (!D.empty() && (D.channels() != 1 || (D.rows != 1 && D.cols != 1)))
    throw std::runtime_error(file.string() + ": distortion_coefficients must be one row or column of numbers");
  if (m.width <= 0 || m.height <= 0)
    throw std::runtime_error(file.string() + ": image_width and image_height must be positive");
  K.convertTo(K, CV_64F);
  m.camera_matrix = cv::Matx33d(K);
  if (!D.empty()) {
    D.convertTo(D, CV_64F);
    m.distortion.assign(D.begin<double>(), D.end<double>());
  }
  return m;
}

void CameraModel::write(const std::filesystem::path& file) const {
  cv::FileStorage fs(file.string(), cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw std::runtime_error(file.string() + ": cannot write camera file");
  fs << "image_width" << width << "image_height" << height;
  fs << "camera_matrix" << cv::Mat(camera_matrix);
  fs << "distortion_coefficients" << cv::Mat(distortion.empty() ? std::vector<double>(5, 0.0) : distortion).t();
}

}  // namespace visatec
