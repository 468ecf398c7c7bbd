#include "visatec/engine/formats/camera_model.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <cstdint>
#include <stdexcept>

#include "visatec/engine/formats/opencv_yaml.hpp"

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

namespace {

// XML, JSON and compressed files: through OpenCV's parser.
CameraModel read_with_file_storage(const std::filesystem::path& file) {
  if (file.extension() != ".gz") {  // OpenCV's parsers have looped for ever on text holding a NUL byte
    std::ifstream in(file, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find('\0') != std::string::npos)
      throw std::runtime_error(file.string() + ": not an OpenCV calibration file: it holds a NUL byte");
  }
  cv::FileStorage fs;
  // OpenCV's parser throws more than cv::Exception (a std::length_error for a
  // key starting with ':' in a nested YAML map).
  try {
    fs.open(file.string(), cv::FileStorage::READ);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": not an OpenCV calibration file: " + e.what());
  }
  if (!fs.isOpened()) throw std::runtime_error(file.string() + ": cannot open camera file");
  CameraModel m;
  cv::Mat K, D;
  // The sizes are checked before OpenCV reads a matrix, since it allocates what
  // a corrupt header makes of them.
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
  K.convertTo(K, CV_64F);
  m.camera_matrix = cv::Matx33d(K);
  if (!D.empty()) {
    D.convertTo(D, CV_64F);
    m.distortion.assign(D.begin<double>(), D.end<double>());
  }
  return m;
}

CameraModel read_yaml(const std::filesystem::path& file) {
  const OpenCvYamlFile yaml = OpenCvYamlFile::read(file, "an OpenCV calibration file");
  CameraModel m;
  m.width = yaml.integer("image_width");
  m.height = yaml.integer("image_height");
  const cv::Mat K = yaml.matrix("camera_matrix", 9);
  if (K.rows != 3 || K.cols != 3) yaml.fail("camera_matrix", "must be 3x3");
  m.camera_matrix = cv::Matx33d(K);
  if (yaml.contains("distortion_coefficients")) {
    const cv::Mat D = yaml.matrix("distortion_coefficients", 14);
    if (!D.empty() && D.rows != 1 && D.cols != 1)
      yaml.fail("distortion_coefficients", "must be one row or column of numbers");
    m.distortion.assign(D.begin<double>(), D.end<double>());
  }
  return m;
}

}  // namespace

CameraModel CameraModel::read(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw std::runtime_error(file.string() + ": camera file does not exist");
  CameraModel m = is_opencv_yaml_file(file) ? read_yaml(file) : read_with_file_storage(file);
  if (m.width <= 0 || m.height <= 0)
    throw std::runtime_error(file.string() + ": image_width and image_height must be positive");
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
